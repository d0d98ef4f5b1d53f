#include "floorcast/mcl/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <functional>
#include <numbers>
#include <set>
#include <sstream>
#include <variant>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/limits.hpp"
#include "floorcast/core/units.hpp"

namespace floorcast::mcl {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The valid range of every numeric parameter, in the YAML file's unit (docs/parameters.md).
// Lengths and cell sizes are the shared physical quantities of limits.hpp; the rest are the
// model's own. Each is the one rule for its key, whether it came from a file, --set, or (for
// the motion noise) replay's --odometry-noise.
constexpr core::Quantity positive(const core::Quantity& q) {
  return {q.name, q.unit, q.min, q.max, false};
}
constexpr core::Quantity kLength = core::limits::kFloorLength;  // 0 or 0.1 mm..1 km
constexpr core::Quantity kPositiveLength = positive(core::limits::kFloorLength);
constexpr core::Quantity kBinXy = core::limits::kCellSize;  // 1 mm..10 m
// 0 (the ray table's) or a plausible sensor range: 1 cm..1 km.
constexpr core::Quantity kSensorRange{core::limits::kMaxRange.name, core::limits::kMaxRange.unit,
                                      core::limits::kMaxRange.min, core::limits::kMaxRange.max,
                                      true};
// Thrun et al. 2005, p. 136: variances per squared motion; 1 is already a standard deviation
// as large as the motion itself.
constexpr core::Quantity kAlpha{"motion noise coefficient", "", 0.0, 10.0, false};
constexpr core::Quantity kWeight{"mixture weight", "", 0.0, 1.0, false};
constexpr core::Quantity kRate{"rate", "1/m", 1e-3, 1e3, false};
constexpr core::Quantity kMount{"LIDAR mount offset", "m", -10.0, 10.0, false};
constexpr core::Quantity kAngleDeg{"angle", "deg", -360.0, 360.0, false};
constexpr core::Quantity kGateDeg{"angle", "deg", 0.0, 360.0, false};
constexpr core::Quantity kBinDeg{"bin size", "deg", 0.1, 360.0, false};
constexpr core::Quantity kExponent{"likelihood exponent", "", 1e-6, 1.0, false};
constexpr core::Quantity kBeams{"beam count", "", 1.0, double(SensorConfig::kMaxBeams), false};
constexpr core::Quantity kParticles{"particle count", "", 1.0, 1e7, false};
constexpr core::Quantity kKldBound{"probability", "", 1e-6, 0.999, false};
constexpr core::Quantity kFraction{"fraction", "", 1e-6, 1.0, false};
constexpr core::Quantity kInterval{"update count", "", 1.0, 1e6, false};
constexpr core::Quantity kAverageRate{"averaging rate", "", 1e-9, 1.0, false};

struct EnumSpec {
  std::vector<std::string> names;
  std::function<int(MclConfig&)> get;
  std::function<void(MclConfig&, int)> set;
};
template <class E>
EnumSpec enum_spec(std::vector<std::string> names, E& (*ref)(MclConfig&)) {
  return {std::move(names), [ref](MclConfig& c) { return int(ref(c)); },
          [ref](MclConfig& c, int v) { ref(c) = E(v); }};
}
using DoubleRef = std::function<double&(MclConfig&)>;
using IntRef = std::function<int&(MclConfig&)>;
using BoolRef = std::function<bool&(MclConfig&)>;
using U64Ref = std::function<std::uint64_t&(MclConfig&)>;

struct Field {
  ConfigField doc;
  std::variant<DoubleRef, IntRef, BoolRef, U64Ref, EnumSpec> ref;
  double scale = 1.0;  // stored = yaml value * scale (degrees in the file, radians inside)
  // The valid range in the file's unit (MclConfig::validate); none for bools, enums, the seed.
  const core::Quantity* bound = nullptr;
};

const std::vector<Field>& fields() {
  static const std::vector<Field> table = [] {
    std::vector<Field> t;
    auto d = [&](std::string path, std::string unit, std::string meaning, const core::Quantity& q,
                 DoubleRef r, double scale = 1.0) {
      t.push_back(
          {{std::move(path), std::move(unit), std::move(meaning)}, std::move(r), scale, &q});
    };
    auto i = [&](std::string path, std::string unit, std::string meaning, const core::Quantity& q,
                 IntRef r) {
      t.push_back({{std::move(path), std::move(unit), std::move(meaning)}, std::move(r), 1.0, &q});
    };
    auto b = [&](std::string path, std::string meaning, BoolRef r) {
      t.push_back({{std::move(path), "bool", std::move(meaning)}, std::move(r)});
    };
    auto e = [&](std::string path, std::string meaning, EnumSpec spec) {
      t.push_back({{std::move(path), "enum", std::move(meaning)}, std::move(spec)});
    };
    // clang-format off
    d("motion.alpha1", "rad^2/rad^2", "rotation noise from rotation", kAlpha, [](MclConfig& c) -> double& { return c.motion.alpha1; });
    d("motion.alpha2", "rad^2/m^2", "rotation noise from translation", kAlpha, [](MclConfig& c) -> double& { return c.motion.alpha2; });
    d("motion.alpha3", "m^2/m^2", "translation noise from translation", kAlpha, [](MclConfig& c) -> double& { return c.motion.alpha3; });
    d("motion.alpha4", "m^2/rad^2", "translation noise from rotation", kAlpha, [](MclConfig& c) -> double& { return c.motion.alpha4; });
    e("motion.noise", "noise distribution of the motion samples: gaussian | triangular", enum_spec<MotionNoise>({"gaussian", "triangular"}, [](MclConfig& c) -> MotionNoise& { return c.motion.noise; }));
    d("motion.min_translation_for_heading_m", "m", "below this translation delta_rot1 is 0", kLength, [](MclConfig& c) -> double& { return c.motion.min_translation_for_heading_m; });
    b("motion.uncertain_short_direction", "perturb rotations as if |rot1| were 90 degrees when the translation is shorter than its own noise", [](MclConfig& c) -> bool& { return c.motion.uncertain_short_direction; });
    e("sensor.model", "measurement model: beam | likelihood_field", enum_spec<SensorModelKind>({"beam", "likelihood_field"}, [](MclConfig& c) -> SensorModelKind& { return c.sensor.model; }));
    i("sensor.beams", "count", "bearings used per scan, spread evenly", kBeams, [](MclConfig& c) -> int& { return c.sensor.beams; });
    d("sensor.z_hit", "1", "weight of p_hit (z_hit + z_short + z_max + z_rand = 1)", kWeight, [](MclConfig& c) -> double& { return c.sensor.z_hit; });
    d("sensor.z_short", "1", "weight of p_short", kWeight, [](MclConfig& c) -> double& { return c.sensor.z_short; });
    d("sensor.z_max", "1", "weight of p_max (0 unless use_max_readings)", kWeight, [](MclConfig& c) -> double& { return c.sensor.z_max; });
    d("sensor.z_rand", "1", "weight of p_rand", kWeight, [](MclConfig& c) -> double& { return c.sensor.z_rand; });
    d("sensor.sigma_hit_m", "m", "standard deviation of p_hit", kPositiveLength, [](MclConfig& c) -> double& { return c.sensor.sigma_hit_m; });
    d("sensor.lambda_short_per_m", "1/m", "rate of the p_short exponential", kRate, [](MclConfig& c) -> double& { return c.sensor.lambda_short_per_m; });
    d("sensor.max_range_m", "m", "sensor maximum range z_max; readings at or beyond it are no-returns (0: the ray table's max range)", kSensorRange, [](MclConfig& c) -> double& { return c.sensor.max_range_m; });
    d("sensor.min_range_m", "m", "readings closer than this are invalid", kLength, [](MclConfig& c) -> double& { return c.sensor.min_range_m; });
    b("sensor.use_max_readings", "score no-returns as z = max_range with p_max (else drop them)", [](MclConfig& c) -> bool& { return c.sensor.use_max_readings; });
    d("sensor.mount_x_m", "m", "LIDAR position in the robot frame, forward", kMount, [](MclConfig& c) -> double& { return c.sensor.mount_x_m; });
    d("sensor.mount_y_m", "m", "LIDAR position in the robot frame, left", kMount, [](MclConfig& c) -> double& { return c.sensor.mount_y_m; });
    d("sensor.mount_yaw_deg", "deg", "LIDAR heading in the robot frame, counter-clockwise", kAngleDeg, [](MclConfig& c) -> double& { return c.sensor.mount_yaw_rad; }, kDeg);
    d("sensor.likelihood_exponent", "1", "tempering: weights use p(z | x)^exponent", kExponent, [](MclConfig& c) -> double& { return c.sensor.likelihood_exponent; });
    d("sensor.global_sigma_hit_m", "m", "sigma_hit of the beam model until a global localization has converged", kPositiveLength, [](MclConfig& c) -> double& { return c.sensor.global_sigma_hit_m; });
    d("sensor.global_likelihood_exponent", "1", "likelihood exponent until a global localization has converged", kExponent, [](MclConfig& c) -> double& { return c.sensor.global_likelihood_exponent; });
    d("sensor.field_max_distance_m", "m", "likelihood field: distances are clamped to this", kPositiveLength, [](MclConfig& c) -> double& { return c.sensor.field_max_distance_m; });
    i("particles.count", "count", "particles (fixed count; initial count with KLD)", kParticles, [](MclConfig& c) -> int& { return c.particles.count; });
    b("particles.kld", "adapt the particle count by KLD-sampling", [](MclConfig& c) -> bool& { return c.particles.kld; });
    i("particles.min_count", "count", "KLD: fewest particles", kParticles, [](MclConfig& c) -> int& { return c.particles.min_count; });
    i("particles.max_count", "count", "KLD: most particles (the preallocated capacity)", kParticles, [](MclConfig& c) -> int& { return c.particles.max_count; });
    d("particles.kld_epsilon", "1", "KLD: bound on the K-L divergence", kKldBound, [](MclConfig& c) -> double& { return c.particles.kld_epsilon; });
    d("particles.kld_delta", "1", "KLD: probability that the bound is exceeded", kKldBound, [](MclConfig& c) -> double& { return c.particles.kld_delta; });
    d("particles.kld_bin_xy_m", "m", "KLD: histogram bin size in x and y", kBinXy, [](MclConfig& c) -> double& { return c.particles.kld_bin_xy_m; });
    d("particles.kld_bin_theta_deg", "deg", "KLD: histogram bin size in heading", kBinDeg, [](MclConfig& c) -> double& { return c.particles.kld_bin_theta_rad; }, kDeg);
    e("resampling.method", "systematic | multinomial", enum_spec<ResamplerKind>({"systematic", "multinomial"}, [](MclConfig& c) -> ResamplerKind& { return c.resampling.method; }));
    d("resampling.neff_fraction", "1", "resample when N_eff < neff_fraction * N", kFraction, [](MclConfig& c) -> double& { return c.resampling.neff_fraction; });
    i("resampling.interval", "updates", "consider resampling every n-th sensor update", kInterval, [](MclConfig& c) -> int& { return c.resampling.interval; });
    d("recovery.alpha_slow", "1", "augmented MCL: decay of the long-term likelihood average", kAverageRate, [](MclConfig& c) -> double& { return c.recovery.alpha_slow; });
    d("recovery.alpha_fast", "1", "augmented MCL: decay of the short-term likelihood average", kAverageRate, [](MclConfig& c) -> double& { return c.recovery.alpha_fast; });
    b("recovery.inject", "inject uniform particles with probability max(0, 1 - w_fast / w_slow)", [](MclConfig& c) -> bool& { return c.recovery.inject; });
    d("gating.min_distance_m", "m", "motion needed before a scan updates the filter", kLength, [](MclConfig& c) -> double& { return c.gating.min_distance_m; });
    d("gating.min_angle_deg", "deg", "rotation needed before a scan updates the filter", kGateDeg, [](MclConfig& c) -> double& { return c.gating.min_angle_rad; }, kDeg);
    d("estimate.cluster_xy_m", "m", "cluster bin size in x and y", kBinXy, [](MclConfig& c) -> double& { return c.estimate.cluster_xy_m; });
    d("estimate.cluster_theta_deg", "deg", "cluster bin size in heading", kBinDeg, [](MclConfig& c) -> double& { return c.estimate.cluster_theta_rad; }, kDeg);
    d("estimate.converged_weight", "1", "global localization converged: share of the weight in the best cluster", kFraction, [](MclConfig& c) -> double& { return c.estimate.converged_weight; });
    d("estimate.converged_sd_m", "m", "global localization converged: best cluster's position standard deviations below", kPositiveLength, [](MclConfig& c) -> double& { return c.estimate.converged_sd_m; });
    t.push_back({{"seed", "integer", "seed of every random draw"}, U64Ref([](MclConfig& c) -> std::uint64_t& { return c.seed; })});
    // clang-format on
    return t;
  }();
  return table;
}

const Field* find_field(std::string_view path) {
  for (const auto& f : fields())
    if (f.doc.path == path) return &f;
  return nullptr;
}

std::string known_keys() {
  std::string s;
  for (const auto& f : fields()) s += (s.empty() ? "" : ", ") + f.doc.path;
  return s;
}

template <class T>
T scalar_as(const YAML::Node& node, std::string_view source, const std::string& key,
            const char* expected) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    core::fail(source, ":", node.Mark().line + 1, ": ", key, ": '", node.Scalar(), "' is not ",
               expected);
  }
}

void set_field(MclConfig& c, const Field& f, const YAML::Node& node, std::string_view source) {
  const std::string& key = f.doc.path;
  if (!node.IsScalar())
    core::fail(source, ":", node.Mark().line + 1, ": ", key, ": expected a scalar value");
  std::visit(
      [&](const auto& ref) {
        using R = std::decay_t<decltype(ref)>;
        if constexpr (std::is_same_v<R, DoubleRef>) {
          // A length or angle key (*_m, *_deg) also takes a value with a unit of its kind
          // (7cm, 0.1rad), as --set and every tool's options do (core::parse_in_unit); a bare
          // number stays in the key's unit.
          const std::string_view unit = core::unit_of_key(key);
          double v = 0;
          if (!unit.empty() && !YAML::convert<double>::decode(node, v))
            v = core::parse_in_unit(node.Scalar(), unit,
                                    core::str_cat(source, ":", node.Mark().line + 1, ": ", key));
          else
            v = scalar_as<double>(node, source, key, "a number");
          if (!std::isfinite(v)) core::fail(source, ": ", key, ": value is not finite");
          ref(c) = v * f.scale;
        } else if constexpr (std::is_same_v<R, IntRef>) {
          ref(c) = scalar_as<int>(node, source, key, "an integer");
        } else if constexpr (std::is_same_v<R, BoolRef>) {
          ref(c) = scalar_as<bool>(node, source, key, "true or false");
        } else if constexpr (std::is_same_v<R, U64Ref>) {
          ref(c) = scalar_as<std::uint64_t>(node, source, key, "a non-negative integer");
        } else {
          const std::string s = node.Scalar();
          for (std::size_t k = 0; k < ref.names.size(); ++k)
            if (ref.names[k] == s) {
              ref.set(c, int(k));
              return;
            }
          std::string options;
          for (const auto& n : ref.names) options += (options.empty() ? "" : " | ") + n;
          core::fail(source, ":", node.Mark().line + 1, ": ", key, ": '", s, "' is not one of ",
                     options);
        }
      },
      f.ref);
}

std::string format_value(const MclConfig& config, const Field& f) {
  MclConfig& c = const_cast<MclConfig&>(config);  // the accessors are shared with the setters
  std::ostringstream out;
  out.precision(12);
  std::visit(
      [&](const auto& ref) {
        using R = std::decay_t<decltype(ref)>;
        if constexpr (std::is_same_v<R, DoubleRef>) {
          out << ref(c) / f.scale;
        } else if constexpr (std::is_same_v<R, BoolRef>) {
          out << (ref(c) ? "true" : "false");
        } else if constexpr (std::is_same_v<R, EnumSpec>) {
          out << ref.names.at(std::size_t(ref.get(c)));
        } else {
          out << ref(c);
        }
      },
      f.ref);
  return out.str();
}

}  // namespace

const std::vector<ConfigField>& config_fields() {
  static const std::vector<ConfigField> docs = [] {
    std::vector<ConfigField> v;
    for (const auto& f : fields()) v.push_back(f.doc);
    return v;
  }();
  return docs;
}

MclConfig parse_config_yaml(std::string_view yaml, std::string_view source, const MclConfig& base) {
  MclConfig c = base;
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml));
  } catch (const YAML::Exception& e) {
    core::fail(source, ":", e.mark.line + 1, ": not valid YAML: ", e.msg);
  }
  if (root.IsNull()) return c;
  if (!root.IsMap()) core::fail(source, ": expected a mapping of sections (motion, sensor, ...)");
  for (const auto& top : root) {
    const std::string name = top.first.as<std::string>();
    if (top.second.IsMap()) {
      for (const auto& kv : top.second) {
        const std::string key = name + "." + kv.first.as<std::string>();
        const Field* f = find_field(key);
        if (!f)
          core::fail(source, ":", kv.first.Mark().line + 1, ": unknown key '", key,
                     "' (known: ", known_keys(), ")");
        set_field(c, *f, kv.second, source);
      }
    } else {
      const Field* f = find_field(name);
      if (!f)
        core::fail(source, ":", top.first.Mark().line + 1, ": unknown key '", name,
                   "' (known: ", known_keys(), ")");
      set_field(c, *f, top.second, source);
    }
  }
  return c;
}

MclConfig load_config_file(const std::string& path, const MclConfig& base) {
  return parse_config_yaml(core::read_file(path, std::size_t{1} << 20), path, base);
}

void apply_config_override(MclConfig& config, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    core::fail("--set '", assignment, "': expected section.key=value");
  const std::string key(assignment.substr(0, eq));
  const Field* f = find_field(key);
  if (!f) core::fail("--set: unknown key '", key, "' (known: ", known_keys(), ")");
  const std::string_view value = assignment.substr(eq + 1);
  // A length or angle key (named *_m, *_deg) also takes a unit suffix, as every tool's options
  // do (core/units.hpp, docs/conventions.md): --set sensor.sigma_hit_m=7cm,
  // --set gating.min_angle_deg=0.1rad. A bare number stays in the key's own unit; a unit of
  // another kind (sensor.max_range_m=30deg) is refused naming the key and the value.
  const auto* number = std::get_if<DoubleRef>(&f->ref);
  const std::string_view unit = core::unit_of_key(key);
  if (number && !unit.empty()) {
    (*number)(config) = core::parse_in_unit(value, unit, "--set " + key) * f->scale;
    return;
  }
  set_field(config, *f, YAML::Node(std::string(value)), "--set");
}

std::string config_to_yaml(const MclConfig& config) {
  std::ostringstream out;
  std::string section;
  for (const auto& f : fields()) {
    const auto dot = f.doc.path.find('.');
    const std::string s = dot == std::string::npos ? "" : f.doc.path.substr(0, dot);
    const std::string key = dot == std::string::npos ? f.doc.path : f.doc.path.substr(dot + 1);
    if (s != section) {
      section = s;
      if (!s.empty()) out << s << ":\n";
    }
    out << (s.empty() ? "" : "  ") << key << ": " << format_value(config, f) << "  # ["
        << f.doc.unit << "] " << f.doc.meaning << "\n";
  }
  return out.str();
}

namespace {

// Every bounded field of `c` whose path starts with `section` against its range, named
// `prefix` + the path (less the section when `strip` is set: "--odometry-noise alpha1").
void check_bounds(const MclConfig& config, std::string_view section, std::string_view prefix,
                  bool strip) {
  MclConfig& c = const_cast<MclConfig&>(config);  // the accessors are shared with the setters
  for (const Field& f : fields()) {
    if (!f.bound || !std::string_view(f.doc.path).starts_with(section)) continue;
    const std::string what =
        core::str_cat(prefix, strip ? f.doc.path.substr(section.size()) : f.doc.path);
    std::visit(
        [&](const auto& ref) {
          using R = std::decay_t<decltype(ref)>;
          if constexpr (std::is_same_v<R, DoubleRef>)
            f.bound->check(ref(c) / f.scale, what);
          else if constexpr (std::is_same_v<R, IntRef>)
            f.bound->check(double(ref(c)), what);
        },
        f.ref);
  }
}

}  // namespace

void MotionConfig::validate(std::string_view what) const {
  MclConfig c;
  c.motion = *this;
  check_bounds(c, "motion.", core::str_cat(what, " "), true);
}

void MclConfig::validate() const {
  // Each value against its own range (the field table), then the rules that tie values together.
  check_bounds(*this, "", "config: ", false);
  const double sum = sensor.z_hit + sensor.z_short + sensor.z_max + sensor.z_rand;
  if (std::abs(sum - 1.0) > 1e-6)
    core::fail("config: sensor.z_hit + z_short + z_max + z_rand = ", sum, ": expected 1");
  if (!sensor.use_max_readings && sensor.z_max != 0.0)
    core::fail("config: sensor.z_max = ", sensor.z_max,
               ": expected 0 when sensor.use_max_readings is false (no-returns are dropped)");
  if (sensor.z_hit + sensor.z_rand <= 0)
    core::fail(
        "config: sensor.z_hit + z_rand must be > 0 (every reading needs a non-zero density)");
  if (sensor.max_range_m > 0 && sensor.min_range_m >= sensor.max_range_m)
    core::fail("config: sensor.min_range_m = ", sensor.min_range_m,
               ": expected < sensor.max_range_m = ", sensor.max_range_m);
  if (particles.kld) {
    if (particles.min_count > particles.max_count)
      core::fail("config: particles.min_count = ", particles.min_count,
                 ", max_count = ", particles.max_count, ": expected min_count <= max_count");
    if (particles.count < particles.min_count || particles.count > particles.max_count)
      core::fail("config: particles.count = ", particles.count, ": expected within [",
                 particles.min_count, ", ", particles.max_count,
                 "] (particles.min_count, max_count) when particles.kld");
  }
  if (recovery.alpha_slow > recovery.alpha_fast)
    core::fail("config: recovery.alpha_slow = ", recovery.alpha_slow,
               ", alpha_fast = ", recovery.alpha_fast,
               ": expected 0 < alpha_slow <= alpha_fast <= 1 (recovery.inject: false"
               " disables injection)");
}

MclConfig MclConfig::for_table(double table_max_range_m) const {
  if (!(table_max_range_m > 0))
    core::fail("config: the ray table's max range ", table_max_range_m, " m: expected > 0");
  MclConfig c = *this;
  if (c.sensor.max_range_m == 0) {
    c.sensor.max_range_m = table_max_range_m;
  } else if (c.sensor.max_range_m > table_max_range_m * (1 + 1e-9)) {
    core::fail("config: sensor.max_range_m = ", c.sensor.max_range_m,
               " m is beyond the ray table's max range of ", table_max_range_m,
               " m (the table cannot say what lies farther): set it to at most ", table_max_range_m,
               ", or 0 for the table's, or cast the table farther (raycast-gen --max-range)");
  }
  c.validate();
  return c;
}

}  // namespace floorcast::mcl
