#include "floorcast/manifest/building.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"

namespace floorcast::manifest {
namespace fs = std::filesystem;

double metres_per(LengthUnit u) {
  switch (u) {
    case LengthUnit::Millimetre:
      return 0.001;
    case LengthUnit::Centimetre:
      return 0.01;
    case LengthUnit::Metre:
      return 1.0;
  }
  return 1.0;
}

const char* to_string(LengthUnit u) {
  switch (u) {
    case LengthUnit::Millimetre:
      return "mm";
    case LengthUnit::Centimetre:
      return "cm";
    case LengthUnit::Metre:
      return "m";
  }
  return "m";
}

const ModuleSpec& Building::module(int id) const {
  for (const auto& m : modules)
    if (m.id == id) return m;
  core::fail(file.string(), ": no module ", id, " (modules are ",
             modules.empty() ? -1 : modules.front().id, "..",
             modules.empty() ? -1 : modules.back().id, ")");
}

std::vector<artifacts::Portal> Building::portals_of(int id) const {
  std::vector<artifacts::Portal> out;
  for (const auto& p : portals) {
    if (p.from.module == id) out.push_back({p.id, p.kind, p.to.module, p.from.a, p.from.b});
    if (p.to.module == id) out.push_back({p.id, p.kind, p.from.module, p.to.a, p.to.b});
  }
  return out;
}

namespace {

// A YAML node with the dotted key path and file it came from, so that every error says where.
class Field {
 public:
  Field(YAML::Node node, std::string path, const fs::path* file)
      : node_(std::move(node)), path_(std::move(path)), file_(file) {}

  [[noreturn]] void error(const std::string& what) const {
    const auto mark = node_.Mark();
    core::fail(file_->string(), mark.line >= 0 ? core::str_cat(":", mark.line + 1) : std::string(),
               ": ", path_.empty() ? std::string("top level") : "'" + path_ + "'", ": ", what);
  }

  bool has(const std::string& key) const { return node_.IsMap() && node_[key]; }
  Field operator[](const std::string& key) const {
    if (!node_.IsMap()) error("expected a mapping");
    const YAML::Node child = node_[key];
    if (!child) error("missing key '" + key + "'");
    return Field(child, path_.empty() ? key : path_ + "." + key, file_);
  }
  Field at(std::size_t i) const {
    return Field(node_[i], core::str_cat(path_, "[", i, "]"), file_);
  }
  std::size_t size() const { return node_.size(); }

  // Every key must be one of `allowed`: a typo is an error, never silently ignored.
  void allow_only(std::initializer_list<const char*> allowed) const {
    if (!node_.IsMap()) error("expected a mapping");
    const std::set<std::string> ok(allowed.begin(), allowed.end());
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (!ok.count(key)) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        Field(kv.first, path_.empty() ? key : path_ + "." + key, file_)
            .error("unknown key (expected one of: " + list + ")");
      }
    }
  }

  std::string as_string() const {
    if (!node_.IsScalar()) error("expected a string");
    return node_.Scalar();
  }
  double as_double() const {
    if (!node_.IsScalar()) error("expected a number");
    double v = 0;
    try {
      v = node_.as<double>();
    } catch (const YAML::Exception&) {
      error("expected a number, got '" + node_.Scalar() + "'");
    }
    if (!std::isfinite(v)) error("expected a finite number, got '" + node_.Scalar() + "'");
    return v;
  }
  double as_positive() const {
    const double v = as_double();
    if (!(v > 0)) error(core::str_cat("expected a number > 0, got ", v));
    return v;
  }
  int as_int(int lo, int hi) const {
    if (!node_.IsScalar()) error("expected an integer");
    long v = 0;
    try {
      v = node_.as<long>();
    } catch (const YAML::Exception&) {
      error("expected an integer, got '" + node_.Scalar() + "'");
    }
    if (v < lo || v > hi)
      error(core::str_cat("expected an integer in ", lo, "..", hi, ", got ", v));
    return int(v);
  }
  core::Vec2 as_vec2() const {
    if (!node_.IsSequence() || node_.size() != 2) error("expected a point [x, y]");
    return {at(0).as_double(), at(1).as_double()};
  }
  std::vector<core::Vec2> as_points() const {
    if (!node_.IsSequence()) error("expected a list of points [[x, y], ...]");
    std::vector<core::Vec2> out;
    for (std::size_t i = 0; i < node_.size(); ++i) out.push_back(at(i).as_vec2());
    return out;
  }
  void require_sequence() const {
    if (!node_.IsSequence()) error("expected a list");
  }
  fs::path as_existing_file(const fs::path& base) const {
    const fs::path p = base / as_string();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) error("file " + p.string() + " does not exist");
    return p;
  }
  LengthUnit as_unit() const {
    const std::string s = as_string();
    if (s == "mm") return LengthUnit::Millimetre;
    if (s == "cm") return LengthUnit::Centimetre;
    if (s == "m") return LengthUnit::Metre;
    error("expected mm, cm or m, got '" + s + "'");
  }

 private:
  YAML::Node node_;
  std::string path_;
  const fs::path* file_;
};

// Keys a module entry shares with `defaults`.
void read_module_options(const Field& f, ModuleSpec& m, const fs::path& base) {
  if (f.has("pixel_size_m")) m.pixel_size_m = f["pixel_size_m"].as_positive();
  if (f.has("resolution_m")) m.resolution_m = f["resolution_m"].as_positive();
  if (f.has("csv_units")) m.csv_units = f["csv_units"].as_unit();
  if (f.has("gap_close_m")) {
    m.gap_close_m = f["gap_close_m"].as_double();
    if (m.gap_close_m < 0) f["gap_close_m"].error("expected a length >= 0");
  }
  if (f.has("origin_m")) m.origin_m = f["origin_m"].as_vec2();
  if (f.has("building_offset_m")) m.building_offset_m = f["building_offset_m"].as_vec2();
  if (f.has("floor")) m.floor = f["floor"].as_int(-100, 1000);
  if (f.has("ink")) {
    const std::string text = f["ink"].as_string();
    m.ink_auto = text == "auto";
    m.ink.clear();
    if (!m.ink_auto) {
      try {
        m.ink = core::parse_ink_list(text, "ink");
      } catch (const core::Error& e) {
        f["ink"].error(core::str_cat(e.what(), " (or auto)"));
      }
    }
  }
  if (f.has("ink_tolerance")) {
    m.ink_tolerance = f["ink_tolerance"].as_double();
    if (!(m.ink_tolerance >= 1 && m.ink_tolerance <= 200))
      f["ink_tolerance"].error("expected an RGB distance in [1, 200]");
  }
  if (f.has("walls")) m.walls = f["walls"].as_existing_file(base);
  if (f.has("boundary")) m.boundary = f["boundary"].as_existing_file(base);
}

PortalEnd read_portal_end(const Field& f, const Building& b) {
  f.allow_only({"module", "segment"});
  PortalEnd e;
  const Field mod = f["module"];
  e.module = mod.as_int(0, 1'000'000);
  if (std::none_of(b.modules.begin(), b.modules.end(),
                   [&](const ModuleSpec& m) { return m.id == e.module; }))
    mod.error(core::str_cat("no module ", e.module, " in this building"));
  const auto seg = f["segment"].as_points();
  if (seg.size() != 2) f["segment"].error("expected two points [[x0, y0], [x1, y1]]");
  if (seg[0] == seg[1]) f["segment"].error("the two ends are the same point");
  e.a = seg[0];
  e.b = seg[1];
  return e;
}

// yaml-cpp keeps every key of a mapping as parsed but lookups return the first, so a repeated
// key (a module's `seeds` pasted twice, the second meant) would be ignored silently: refuse it,
// naming both lines. Walks the whole document (mappings in sequences in mappings...).
void refuse_duplicate_keys(const YAML::Node& node, const fs::path& file, const std::string& path) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      refuse_duplicate_keys(node[i], file, core::str_cat(path, "[", i, "]"));
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> seen;  // key -> first line (1-based)
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string key = it->first.Scalar();
    const int line = it->first.Mark().line + 1;
    const std::string where = path.empty() ? key : path + "." + key;
    if (const auto [at, fresh] = seen.emplace(key, line); !fresh)
      core::fail(file.string(), ":", line, ": duplicate key '", where, "' (first at line ",
                 at->second, "): YAML reads only the first; remove one");
    refuse_duplicate_keys(it->second, file, where);
  }
}

}  // namespace

Building load_building(const fs::path& path) {
  const std::string text = core::read_file(path, std::size_t{16} << 20);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    core::fail(path.string(), ":", e.mark.line + 1, ":", e.mark.column + 1,
               ": YAML syntax error: ", e.msg);
  }
  refuse_duplicate_keys(root, path, "");
  Building b;
  b.file = path;
  // Sources resolve against the manifest's own directory, as absolute paths (building.hpp).
  const fs::path base = fs::absolute(path).parent_path();
  const Field top(root, "", &b.file);
  top.allow_only({"format_version", "name", "robot_radius_m", "clearance_m", "defaults", "modules",
                  "portals"});
  if (top["format_version"].as_int(1, 1000) != 1)
    top["format_version"].error("this build reads format_version 1");
  b.name = top["name"].as_string();
  if (top.has("robot_radius_m")) b.robot_radius_m = top["robot_radius_m"].as_positive();
  if (top.has("clearance_m")) {
    b.clearance_m = top["clearance_m"].as_double();
    if (b.clearance_m < 0) top["clearance_m"].error("expected a length >= 0");
  }

  ModuleSpec defaults;
  if (top.has("defaults")) {
    const Field d = top["defaults"];
    d.allow_only({"pixel_size_m", "resolution_m", "csv_units", "gap_close_m", "floor", "ink",
                  "ink_tolerance"});
    read_module_options(d, defaults, base);
  }

  const Field mods = top["modules"];
  mods.require_sequence();
  if (mods.size() == 0) mods.error("a building needs at least one module");
  for (std::size_t i = 0; i < mods.size(); ++i) {
    const Field f = mods.at(i);
    f.allow_only({"id", "name", "plan", "walls", "boundary", "pixel_size_m", "resolution_m",
                  "csv_units", "origin_m", "building_offset_m", "floor", "seeds", "gap_close_m",
                  "ink", "ink_tolerance"});
    ModuleSpec m = defaults;
    m.id = f["id"].as_int(0, 999);
    for (const auto& other : b.modules)
      if (other.id == m.id) f["id"].error(core::str_cat("module id ", m.id, " appears twice"));
    m.name = f.has("name") ? f["name"].as_string() : core::str_cat("module ", m.id);
    m.plan = f["plan"].as_existing_file(base);
    read_module_options(f, m, base);
    if (f.has("seeds")) m.seeds = f["seeds"].as_points();
    if (m.resolution_m + 1e-12 < m.pixel_size_m)
      f.error(core::str_cat("resolution_m ", m.resolution_m,
                            " is finer than the print's pixel_size_m ", m.pixel_size_m));
    b.modules.push_back(std::move(m));
  }
  std::sort(b.modules.begin(), b.modules.end(),
            [](const auto& x, const auto& y) { return x.id < y.id; });

  if (top.has("portals")) {
    const Field ps = top["portals"];
    ps.require_sequence();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const Field f = ps.at(i);
      f.allow_only({"id", "kind", "from", "to"});
      PortalSpec p;
      p.id = f["id"].as_string();
      for (const auto& other : b.portals)
        if (other.id == p.id) f["id"].error("portal id '" + p.id + "' appears twice");
      try {
        p.kind = artifacts::portal_kind_from_string(f["kind"].as_string());
      } catch (const core::Error& e) {
        f["kind"].error(e.what());
      }
      p.from = read_portal_end(f["from"], b);
      p.to = read_portal_end(f["to"], b);
      if (p.from.module == p.to.module) f.error("a portal must join two different modules");
      b.portals.push_back(std::move(p));
    }
  }
  return b;
}

}  // namespace floorcast::manifest
