#include "floorcast/artifacts/navmesh.hpp"

#include <cmath>
#include <map>
#include <sstream>

#include "common.hpp"
#include "floorcast/core/atomic_file.hpp"

namespace floorcast::artifacts {

const char* to_string(PortalKind k) { return k == PortalKind::Door ? "door" : "lift"; }

PortalKind portal_kind_from_string(const std::string& s) {
  if (s == "door") return PortalKind::Door;
  if (s == "lift") return PortalKind::Lift;
  core::fail("portal kind '", s, "' is unknown: expected door or lift");
}

void NavMesh::validate() const {
  if (!std::isfinite(robot_radius_m) || robot_radius_m < 0)
    core::fail("navmesh: robot radius ", robot_radius_m, " m is invalid");
  // A mesh the robot cannot plan on is not a mesh: map-tools refuses to write one.
  if (triangles.empty()) core::fail("navmesh: has no triangles (no free space to plan on)");
  if (module < -1 || module > kMaxModuleId)
    core::fail("navmesh: module ", module, " is out of range -1 .. ", kMaxModuleId);
  if (adjacency.size() != triangles.size())
    core::fail("navmesh: ", adjacency.size(), " adjacency rows for ", triangles.size(),
               " triangles");
  const auto nv = std::int64_t(vertices.size());
  const auto nt = std::int32_t(triangles.size());
  for (const core::Vec2& v : vertices)
    if (!std::isfinite(v.x) || !std::isfinite(v.y)) core::fail("navmesh: a vertex is not finite");
  for (std::int32_t t = 0; t < nt; ++t) {
    const auto& tri = triangles[std::size_t(t)];
    for (int i = 0; i < 3; ++i)
      if (tri[std::size_t(i)] < 0 || tri[std::size_t(i)] >= nv)
        core::fail("navmesh: triangle ", t, " has vertex index ", tri[std::size_t(i)],
                   " outside 0..", nv - 1);
    const core::Vec2 a = vertices[std::size_t(tri[0])], b = vertices[std::size_t(tri[1])],
                     c = vertices[std::size_t(tri[2])];
    if (!(cross(b - a, c - a) > 0))
      core::fail("navmesh: triangle ", t, " is not counter-clockwise or is degenerate");
    for (int i = 0; i < 3; ++i) {
      const std::int32_t n = adjacency[std::size_t(t)][std::size_t(i)];
      if (n == -1) continue;
      if (n < 0 || n >= nt)
        core::fail("navmesh: triangle ", t, " has neighbour ", n, " outside 0..", nt - 1);
      // The shared edge (u, v) of t is (v, u) in n, and n must point back to t across it.
      const std::int32_t u = tri[std::size_t(i)], v = tri[std::size_t((i + 1) % 3)];
      const auto& ntri = triangles[std::size_t(n)];
      bool back = false;
      for (int j = 0; j < 3; ++j)
        if (ntri[std::size_t(j)] == v && ntri[std::size_t((j + 1) % 3)] == u &&
            adjacency[std::size_t(n)][std::size_t(j)] == t)
          back = true;
      if (!back) core::fail("navmesh: adjacency of triangles ", t, " and ", n, " is not symmetric");
    }
  }
  for (const Portal& p : portals) {
    if (!std::isfinite(p.a.x) || !std::isfinite(p.a.y) || !std::isfinite(p.b.x) ||
        !std::isfinite(p.b.y))
      core::fail("navmesh: portal '", p.id, "' has a non-finite end");
    if (p.target_module < 0 || p.target_module > kMaxModuleId)
      core::fail("navmesh: portal '", p.id, "' leads to module ", p.target_module,
                 ", expected 0 .. ", kMaxModuleId);
    if (p.target_module == module && module >= 0)
      core::fail("navmesh: portal '", p.id, "' leads to its own module ", module);
  }
}

namespace {

void write_polygons(h5::File& f, const std::string& group,
                    const std::vector<PolygonWithHoles>& polys) {
  std::vector<double> points;
  std::vector<std::int64_t> offsets{0};
  std::vector<std::int32_t> owner;
  std::vector<std::uint8_t> is_hole;
  auto add = [&](const Ring& r, std::size_t poly, bool hole) {
    for (const core::Vec2& p : r) {
      points.push_back(p.x);
      points.push_back(p.y);
    }
    offsets.push_back(std::int64_t(points.size() / 2));
    owner.push_back(std::int32_t(poly));
    is_hole.push_back(hole ? 1 : 0);
  };
  for (std::size_t i = 0; i < polys.size(); ++i) {
    add(polys[i].outer, i, false);
    for (const Ring& h : polys[i].holes) add(h, i, true);
  }
  f.create_group(group);
  f.write_dataset(group + "/points", H5T_NATIVE_DOUBLE, {hsize_t(points.size() / 2), 2},
                  points.data());
  f.write_dataset(group + "/ring_offsets", H5T_NATIVE_INT64, {hsize_t(offsets.size())},
                  offsets.data());
  f.write_dataset(group + "/ring_polygon", H5T_NATIVE_INT32, {hsize_t(owner.size())}, owner.data());
  f.write_dataset(group + "/ring_is_hole", H5T_NATIVE_UINT8, {hsize_t(is_hole.size())},
                  is_hole.data());
}

template <class T>
std::vector<T> read_1d(const h5::File& f, const std::string& path, H5T_class_t cls, hid_t type) {
  const auto shape = f.dataset_shape(path, cls, sizeof(T), 1);
  std::vector<T> v(shape[0]);
  if (!v.empty()) f.read_dataset(path, type, v.data());
  return v;
}

template <class T, std::size_t N>
std::vector<std::array<T, N>> read_2d(const h5::File& f, const std::string& path, H5T_class_t cls,
                                      hid_t type) {
  const auto shape = f.dataset_shape(path, cls, sizeof(T), 2);
  if (shape[1] != N)
    core::fail(f.name(), ": dataset ", path, " has ", shape[1], " columns, expected ", N);
  std::vector<std::array<T, N>> v(shape[0]);
  if (!v.empty()) f.read_dataset(path, type, v.data());
  return v;
}

// An offset table (CSR: item i spans [offsets[i], offsets[i + 1]) of `count` elements) is checked
// whole before any element is read through it: first 0, last `count`, never decreasing, so every
// span lies inside the elements (a forged table must not index out of bounds).
void check_offsets(const h5::File& f, const std::string& path,
                   const std::vector<std::int64_t>& offsets, std::size_t count) {
  if (offsets.empty())
    core::fail(f.name(), ": ", path, " is empty: expected at least one offset (0)");
  if (offsets.front() != 0)
    core::fail(f.name(), ": ", path, "[0] = ", offsets.front(), ", expected 0");
  for (std::size_t i = 1; i < offsets.size(); ++i)
    if (offsets[i] < offsets[i - 1] || offsets[i] > std::int64_t(count))
      core::fail(f.name(), ": ", path, "[", i, "] = ", offsets[i], " is outside ", offsets[i - 1],
                 " .. ", count, " (offsets must not decrease nor pass the ", count, " elements)");
  if (offsets.back() != std::int64_t(count))
    core::fail(f.name(), ": ", path, " ends at ", offsets.back(), ", expected ", count,
               " (the element count)");
}

std::vector<PolygonWithHoles> read_polygons(const h5::File& f, const std::string& group) {
  const auto pts = read_2d<double, 2>(f, group + "/points", H5T_FLOAT, H5T_NATIVE_DOUBLE);
  const auto offsets =
      read_1d<std::int64_t>(f, group + "/ring_offsets", H5T_INTEGER, H5T_NATIVE_INT64);
  const auto owner =
      read_1d<std::int32_t>(f, group + "/ring_polygon", H5T_INTEGER, H5T_NATIVE_INT32);
  const auto hole =
      read_1d<std::uint8_t>(f, group + "/ring_is_hole", H5T_INTEGER, H5T_NATIVE_UINT8);
  const std::size_t rings = owner.size();
  if (offsets.size() != rings + 1 || hole.size() != rings)
    core::fail(f.name(), ": ", group, ": ring tables disagree (", offsets.size(), " offsets, ",
               rings, " owners, ", hole.size(), " hole flags)");
  check_offsets(f, group + "/ring_offsets", offsets, pts.size());
  std::vector<PolygonWithHoles> polys;
  for (std::size_t r = 0; r < rings; ++r) {
    if (offsets[r + 1] - offsets[r] < 3)
      core::fail(f.name(), ": ", group, ": ring ", r, " has fewer than 3 points");
    Ring ring;
    for (auto i = offsets[r]; i < offsets[r + 1]; ++i) {
      const auto& p = pts[std::size_t(i)];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
        core::fail(f.name(), ": ", group, ": point ", i, " is not finite");
      ring.push_back({p[0], p[1]});
    }
    if (!hole[r]) {
      if (owner[r] != std::int32_t(polys.size()))
        core::fail(f.name(), ": ", group, ": ring ", r, " starts polygon ", owner[r],
                   " out of order");
      polys.push_back({std::move(ring), {}});
    } else {
      if (polys.empty() || owner[r] != std::int32_t(polys.size() - 1))
        core::fail(f.name(), ": ", group, ": hole ring ", r,
                   " does not follow its polygon's outer ring");
      polys.back().holes.push_back(std::move(ring));
    }
  }
  return polys;
}

}  // namespace

void write_navmesh_file(const std::filesystem::path& path, const NavMesh& mesh,
                        const NavMeshProvenance& provenance) {
  mesh.validate();
  core::write_atomically(path, [&](const std::filesystem::path& tmp) {
    auto f = h5::File::create(tmp, path.string());
    detail::write_header(f, kNavMeshFormat, kNavMeshFormatVersion, provenance.generator);
    f.set_string("source", provenance.source);
    f.set_string("source_sha256", provenance.source_sha256);
    f.set_int("module", mesh.module);
    f.set_double("robot_radius_m", mesh.robot_radius_m);
    write_polygons(f, "/free_space", mesh.free_space);
    write_polygons(f, "/eroded", mesh.eroded);
    f.create_group("/mesh");
    f.write_dataset("/mesh/vertices", H5T_NATIVE_DOUBLE, {hsize_t(mesh.vertices.size()), 2},
                    mesh.vertices.data());
    f.write_dataset("/mesh/triangles", H5T_NATIVE_INT32, {hsize_t(mesh.triangles.size()), 3},
                    mesh.triangles.data());
    f.write_dataset("/mesh/adjacency", H5T_NATIVE_INT32, {hsize_t(mesh.adjacency.size()), 3},
                    mesh.adjacency.data());
    std::vector<double> seg;
    std::vector<std::int32_t> target;
    std::vector<std::uint8_t> kind;
    std::string ids;
    for (const Portal& p : mesh.portals) {
      if (p.id.find('\n') != std::string::npos)
        core::fail(path.string(), ": portal id has a newline");
      seg.insert(seg.end(), {p.a.x, p.a.y, p.b.x, p.b.y});
      target.push_back(p.target_module);
      kind.push_back(std::uint8_t(p.kind));
      ids += p.id + "\n";
    }
    f.create_group("/portals");
    f.write_dataset("/portals/segments", H5T_NATIVE_DOUBLE, {hsize_t(mesh.portals.size()), 4},
                    seg.data());
    f.write_dataset("/portals/target_module", H5T_NATIVE_INT32, {hsize_t(target.size())},
                    target.data());
    f.write_dataset("/portals/kind", H5T_NATIVE_UINT8, {hsize_t(kind.size())}, kind.data());
    f.set_string("portal_ids", ids);
    f.close();
  });
}

NavMeshFile read_navmesh_file(const std::filesystem::path& path) {
  auto f = h5::File::open_read(path);
  detail::check_header(f, kNavMeshFormat, kNavMeshFormatVersion, "map-tools polygons");
  NavMeshFile out;
  out.provenance.generator = f.get_string("generator");
  out.provenance.source = f.get_string("source");
  out.provenance.source_sha256 = f.get_string("source_sha256");
  NavMesh& m = out.mesh;
  m.module = int(f.get_int("module"));
  m.robot_radius_m = f.get_double("robot_radius_m");
  m.free_space = read_polygons(f, "/free_space");
  m.eroded = read_polygons(f, "/eroded");
  for (const auto& v : read_2d<double, 2>(f, "/mesh/vertices", H5T_FLOAT, H5T_NATIVE_DOUBLE))
    m.vertices.push_back({v[0], v[1]});
  m.triangles = read_2d<std::int32_t, 3>(f, "/mesh/triangles", H5T_INTEGER, H5T_NATIVE_INT32);
  m.adjacency = read_2d<std::int32_t, 3>(f, "/mesh/adjacency", H5T_INTEGER, H5T_NATIVE_INT32);
  const auto seg = read_2d<double, 4>(f, "/portals/segments", H5T_FLOAT, H5T_NATIVE_DOUBLE);
  const auto target =
      read_1d<std::int32_t>(f, "/portals/target_module", H5T_INTEGER, H5T_NATIVE_INT32);
  const auto kind = read_1d<std::uint8_t>(f, "/portals/kind", H5T_INTEGER, H5T_NATIVE_UINT8);
  std::vector<std::string> ids;
  {
    std::istringstream in(f.get_string("portal_ids"));
    for (std::string line; std::getline(in, line);) ids.push_back(line);
  }
  if (target.size() != seg.size() || kind.size() != seg.size() || ids.size() != seg.size())
    core::fail(f.name(), ": portal tables disagree (", seg.size(), " segments, ", target.size(),
               " targets, ", kind.size(), " kinds, ", ids.size(), " ids)");
  for (std::size_t i = 0; i < seg.size(); ++i) {
    if (kind[i] > 1)
      core::fail(f.name(), ": portal ", i, " has kind ", int(kind[i]),
                 ", expected 0 (door) or 1 (lift)");
    m.portals.push_back(
        {ids[i], PortalKind(kind[i]), target[i], {seg[i][0], seg[i][1]}, {seg[i][2], seg[i][3]}});
  }
  try {
    m.validate();
  } catch (const core::Error& e) {
    core::fail(f.name(), ": ", e.what());
  }
  return out;
}

}  // namespace floorcast::artifacts
