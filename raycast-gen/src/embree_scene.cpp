#include "floorcast/raycast/embree_scene.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>

#include "floorcast/core/error.hpp"

namespace floorcast::raycast {

namespace {

// Rays travel in the plane z = kRayZ; triangles span z in [-1, 1] with their base at z = -1 and
// apex at z = +1 above the segment's midpoint. At height z the triangle's half-width is
// W (1 - z) / 2, so a ray plane near the base keeps the triangle's bounding box only a little
// longer than the segment (BVH quality) while the slanted edges cross the ray plane exactly at
// the (extended) segment ends.
constexpr float kRayZ = -0.9f;
constexpr double kWidthAtRay = (1.0 - double(kRayZ)) / 2.0;  // 0.95

void error_callback(void*, RTCError code, const char* message) {
  // Embree reports through rtcGetDeviceError as well; the callback only keeps the message.
  (void)code;
  (void)message;
}

}  // namespace

struct EmbreeScene::Impl {
  std::vector<casters::Segment> segments;  // map frame, double: what hits are settled against
  std::vector<double> end_tolerance;       // 1 nm in units of each segment's parameter
  core::Vec2 centre;
  double eps = 0;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  bool coherent = true;

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }

  void check(const char* what) const {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE) core::fail("Embree: ", what, " failed (error ", int(e), ")");
  }

  RTCIntersectContext context() const {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags =
        coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    return ctx;
  }

  // Exact range for a hit on segment `prim` (or no hit), in double, capped at max_range.
  double settle(core::Vec2 origin, core::Vec2 dir, unsigned geom, unsigned prim,
                double max_range) const {
    if (geom == RTC_INVALID_GEOMETRY_ID) return max_range;
    const casters::Segment& s = segments[prim];
    const core::Vec2 e = s.b - s.a, w = s.a - origin;
    const double denom = cross(dir, e);
    if (denom == 0.0) return kUnsettled;
    const double t = cross(w, e) / denom, u = cross(w, dir) / denom;
    // Within 1 nm of the segment's ends counts as a hit on the closed segment; further out the
    // ray met only the extension: let an exact caster decide.
    const double tol = end_tolerance[prim];
    if (!(u >= -tol && u <= 1.0 + tol) || t < 0.0) return kUnsettled;
    return std::min(t, max_range);
  }
};

EmbreeScene::EmbreeScene(std::vector<casters::Segment> segments, const core::GridGeometry& extent,
                         const EmbreeTuning& tuning)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.segments = std::move(segments);
  for (const casters::Segment& s : m.segments) m.end_tolerance.push_back(1e-9 / norm(s.b - s.a));
  m.coherent = tuning.coherent;
  m.centre = extent.origin_m() + 0.5 * core::Vec2{extent.width_m(), extent.height_m()};
  const double half = 0.5 * std::max(extent.width_m(), extent.height_m());
  // Embree's float intersection is good to a few ulps of the coordinates' magnitude; the
  // extension must dominate that so no joint opens. 64 ulps of the half-extent: 0.19 mm for a
  // 50 m map, 4 um for a 1 m test room.
  m.eps = 64.0 * double(FLT_EPSILON) * std::max(half, 1.0);

  m.device = rtcNewDevice(tuning.device_config.empty() ? nullptr : tuning.device_config.c_str());
  if (!m.device) core::fail("Embree: cannot create a device (config '", tuning.device_config, "')");
  rtcSetDeviceErrorFunction(m.device, error_callback, nullptr);
  m.scene = rtcNewScene(m.device);
  int flags = RTC_SCENE_FLAG_NONE;
  if (tuning.robust) flags |= RTC_SCENE_FLAG_ROBUST;
  if (tuning.compact) flags |= RTC_SCENE_FLAG_COMPACT;
  rtcSetSceneFlags(m.scene, RTCSceneFlags(flags));
  const RTCBuildQuality q = tuning.quality == BuildQuality::Low      ? RTC_BUILD_QUALITY_LOW
                            : tuning.quality == BuildQuality::Medium ? RTC_BUILD_QUALITY_MEDIUM
                                                                     : RTC_BUILD_QUALITY_HIGH;
  rtcSetSceneBuildQuality(m.scene, q);

  if (!m.segments.empty()) {
    const std::size_t n = m.segments.size();
    RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geom, q);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * n));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
    if (!v || !idx) m.check("allocating the geometry buffers");
    for (std::size_t i = 0; i < n; ++i) {
      const casters::Segment& s = m.segments[i];
      const core::Vec2 a = s.a - m.centre, b = s.b - m.centre;
      const double len = norm(b - a);
      if (!(len > 0.0)) core::fail("segment ", i, " has zero length");
      const core::Vec2 u = (1.0 / len) * (b - a);
      const core::Vec2 mid = 0.5 * (a + b);
      const double w = (0.5 * len + m.eps) / kWidthAtRay;  // half-width of the base
      const core::Vec2 p0 = mid - w * u, p1 = mid + w * u;
      float* t = v + 9 * i;
      t[0] = float(p0.x), t[1] = float(p0.y), t[2] = -1.0f;
      t[3] = float(p1.x), t[4] = float(p1.y), t[5] = -1.0f;
      t[6] = float(mid.x), t[7] = float(mid.y), t[8] = 1.0f;
      idx[3 * i] = unsigned(3 * i), idx[3 * i + 1] = unsigned(3 * i + 1),
              idx[3 * i + 2] = unsigned(3 * i + 2);
    }
    rtcCommitGeometry(geom);
    rtcAttachGeometry(m.scene, geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(m.scene);
  m.check("building the scene");
}

EmbreeScene::~EmbreeScene() = default;

std::size_t EmbreeScene::segment_count() const { return impl_->segments.size(); }
double EmbreeScene::extension_m() const { return impl_->eps; }

namespace {
// Rays stop a little beyond the max range so that a wall exactly at max range is still seen
// (it reads max range either way).
float far_of(double max_range_m) { return float(max_range_m * (1.0 + 1e-6) + 1e-6); }

// One lane of a 16-ray packet: a horizontal ray in the scene's (centred) frame, no hit yet.
inline void set_lane(RTCRayHit16& rh, int i, core::Vec2 o, float dx, float dy, float tnear,
                     float tfar) {
  rh.ray.org_x[i] = float(o.x);
  rh.ray.org_y[i] = float(o.y);
  rh.ray.org_z[i] = kRayZ;
  rh.ray.tnear[i] = tnear;
  rh.ray.dir_x[i] = dx;
  rh.ray.dir_y[i] = dy;
  rh.ray.dir_z[i] = 0.0f;
  rh.ray.time[i] = 0.0f;
  rh.ray.tfar[i] = tfar;
  rh.ray.mask[i] = ~0u;
  rh.ray.id[i] = unsigned(i);
  rh.ray.flags[i] = 0;
  rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
}
}  // namespace

void EmbreeScene::cast_same_direction16(const core::Vec2* origins, int n, core::Vec2 dir,
                                        double max_range_m, double* out, const float* tnear) const {
  const Impl& m = *impl_;
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  const float dx = float(dir.x), dy = float(dir.y), tfar = far_of(max_range_m);
  for (int i = 0; i < 16; ++i) {
    valid[i] = i < n ? -1 : 0;
    const core::Vec2 o = i < n ? origins[i] - m.centre : core::Vec2{};
    set_lane(rh, i, o, dx, dy, (tnear && i < n) ? tnear[i] : 0.0f, tfar);
  }
  RTCIntersectContext ctx = m.context();
  rtcIntersect16(valid, m.scene, &ctx, &rh);
  for (int i = 0; i < n; ++i)
    out[i] = m.settle(origins[i], dir, rh.hit.geomID[i], rh.hit.primID[i], max_range_m);
}

void EmbreeScene::cast_tile16(const core::Vec2* origins, int n, const core::Vec2* dirs, int count,
                              double max_range_m, double* out) const {
  const Impl& m = *impl_;
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  const float tfar = far_of(max_range_m);
  for (int i = 0; i < 16; ++i) {
    valid[i] = i < n ? -1 : 0;
    const core::Vec2 o = i < n ? origins[i] - m.centre : core::Vec2{};
    rh.ray.org_x[i] = float(o.x);
    rh.ray.org_y[i] = float(o.y);
    rh.ray.org_z[i] = kRayZ;
    rh.ray.dir_z[i] = 0.0f;
    rh.ray.time[i] = 0.0f;
    rh.ray.mask[i] = ~0u;
    rh.ray.id[i] = unsigned(i);
    rh.ray.flags[i] = 0;
  }
  RTCIntersectContext ctx = m.context();
  for (int k = 0; k < count; ++k) {
    const float dx = float(dirs[k].x), dy = float(dirs[k].y);
    for (int i = 0; i < 16; ++i) {
      rh.ray.tnear[i] = 0.0f;
      rh.ray.dir_x[i] = dx;
      rh.ray.dir_y[i] = dy;
      rh.ray.tfar[i] = tfar;
      rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect16(valid, m.scene, &ctx, &rh);
    for (int i = 0; i < n; ++i)
      out[k * 16 + i] =
          m.settle(origins[i], dirs[k], rh.hit.geomID[i], rh.hit.primID[i], max_range_m);
  }
}

void EmbreeScene::cast_same_origin16(core::Vec2 origin, const core::Vec2* dirs, int n,
                                     double max_range_m, double* out) const {
  const Impl& m = *impl_;
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  const core::Vec2 o = origin - m.centre;
  const float tfar = far_of(max_range_m);
  for (int i = 0; i < 16; ++i) {
    valid[i] = i < n ? -1 : 0;
    const core::Vec2 d = i < n ? dirs[i] : core::Vec2{1, 0};
    set_lane(rh, i, o, float(d.x), float(d.y), 0.0f, tfar);
  }
  RTCIntersectContext ctx = m.context();
  rtcIntersect16(valid, m.scene, &ctx, &rh);
  for (int i = 0; i < n; ++i)
    out[i] = m.settle(origin, dirs[i], rh.hit.geomID[i], rh.hit.primID[i], max_range_m);
}

void EmbreeScene::cast_stream(const core::Vec2* origins, const core::Vec2* dirs, int n,
                              double max_range_m, double* out) const {
  const Impl& m = *impl_;
  if (n > kStreamMax) core::fail("Embree stream of ", n, " rays exceeds ", kStreamMax);
  alignas(64) RTCRayHit rh[kStreamMax];
  const float tfar = far_of(max_range_m);
  for (int i = 0; i < n; ++i) {
    const core::Vec2 o = origins[i] - m.centre;
    RTCRay& r = rh[i].ray;
    r.org_x = float(o.x), r.org_y = float(o.y), r.org_z = kRayZ;
    r.tnear = 0.0f;
    r.dir_x = float(dirs[i].x), r.dir_y = float(dirs[i].y), r.dir_z = 0.0f;
    r.time = 0.0f;
    r.tfar = tfar;
    r.mask = ~0u;
    r.id = unsigned(i);
    r.flags = 0;
    rh[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh[i].hit.primID = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext ctx = m.context();
  rtcIntersect1M(m.scene, &ctx, rh, unsigned(n), sizeof(RTCRayHit));
  for (int i = 0; i < n; ++i)
    out[i] = m.settle(origins[i], dirs[i], rh[i].hit.geomID, rh[i].hit.primID, max_range_m);
}

double EmbreeScene::cast1(core::Vec2 origin, core::Vec2 dir, double max_range_m) const {
  const Impl& m = *impl_;
  alignas(16) RTCRayHit rh;
  const core::Vec2 o = origin - m.centre;
  rh.ray.org_x = float(o.x), rh.ray.org_y = float(o.y), rh.ray.org_z = kRayZ;
  rh.ray.tnear = 0.0f;
  rh.ray.dir_x = float(dir.x), rh.ray.dir_y = float(dir.y), rh.ray.dir_z = 0.0f;
  rh.ray.time = 0.0f;
  rh.ray.tfar = far_of(max_range_m);
  rh.ray.mask = ~0u;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext ctx = m.context();
  rtcIntersect1(m.scene, &ctx, &rh);
  return m.settle(origin, dir, rh.hit.geomID, rh.hit.primID, max_range_m);
}

}  // namespace floorcast::raycast
