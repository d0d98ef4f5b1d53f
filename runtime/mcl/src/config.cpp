#include "floorcast/mcl/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <set>
#include <sstream>
#include <variant>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"

namespace floorcast::mcl {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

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
};

const std::vector<Field>& fields() {
  static const std::vector<Field> table = [] {
    std::vector<Field> t;
    auto d = [&](std::string path, std::string unit, std::string meaning, DoubleRef r,
                 double scale = 1.0) {
      t.push_back({{std::move(path), std::move(unit), std::move(meaning)}, std::move(r), scale});
    };
    auto i = [&](std::string path, std::string unit, std::string meaning, IntRef r) {
      t.push_back({{std::move(path), std::move(unit), std::move(meaning)}, std::move(r)});
    };
    auto b = [&](std::string path, std::string meaning, BoolRef r) {
      t.push_back({{std::move(path), "bool", std::move(meaning)}, std::move(r)});
    };
    auto e = [&](std::string path, std::string meaning, EnumSpec spec) {
      t.push_back({{std::move(path), "enum", std::move(meaning)}, std::move(spec)});
    };
    // clang-format off
    d("motion.alpha1", "rad^2/rad^2", "rotation noise from rotation", [](MclConfig& c) -> double& { return c.motion.alpha1; });
    d("motion.alpha2", "rad^2/m^2", "rotation noise from translation", [](MclConfig& c) -> double& { return c.motion.alpha2; });
    d("motion.alpha3", "m^2/m^2", "translation noise from translation", [](MclConfig& c) -> double& { return c.motion.alpha3; });
    d("motion.alpha4", "m^2/rad^2", "translation noise from rotation", [](MclConfig& c) -> double& { return c.motion.alpha4; });
    e("motion.noise", "noise distribution of the motion samples: gaussian | triangular", enum_spec<MotionNoise>({"gaussian", "triangular"}, [](MclConfig& c) -> MotionNoise& { return c.motion.noise; }));
    d("motion.min_translation_for_heading_m", "m", "below this translation delta_rot1 is 0", [](MclConfig& c) -> double& { return c.motion.min_translation_for_heading_m; });
    b("motion.uncertain_short_direction", "perturb rotations as if |rot1| were 90 degrees when the translation is shorter than its own noise", [](MclConfig& c) -> bool& { return c.motion.uncertain_short_direction; });
    e("sensor.model", "measurement model: beam | likelihood_field", enum_spec<SensorModelKind>({"beam", "likelihood_field"}, [](MclConfig& c) -> SensorModelKind& { return c.sensor.model; }));
    i("sensor.beams", "count", "bearings used per scan, spread evenly", [](MclConfig& c) -> int& { return c.sensor.beams; });
    d("sensor.z_hit", "1", "weight of p_hit (z_hit + z_short + z_max + z_rand = 1)", [](MclConfig& c) -> double& { return c.sensor.z_hit; });
    d("sensor.z_short", "1", "weight of p_short", [](MclConfig& c) -> double& { return c.sensor.z_short; });
    d("sensor.z_max", "1", "weight of p_max (0 unless use_max_readings)", [](MclConfig& c) -> double& { return c.sensor.z_max; });
    d("sensor.z_rand", "1", "weight of p_rand", [](MclConfig& c) -> double& { return c.sensor.z_rand; });
    d("sensor.sigma_hit_m", "m", "standard deviation of p_hit", [](MclConfig& c) -> double& { return c.sensor.sigma_hit_m; });
    d("sensor.lambda_short_per_m", "1/m", "rate of the p_short exponential", [](MclConfig& c) -> double& { return c.sensor.lambda_short_per_m; });
    d("sensor.max_range_m", "m", "sensor maximum range z_max; readings at or beyond it are no-returns (0: the ray table's max range)", [](MclConfig& c) -> double& { return c.sensor.max_range_m; });
    d("sensor.min_range_m", "m", "readings closer than this are invalid", [](MclConfig& c) -> double& { return c.sensor.min_range_m; });
    b("sensor.use_max_readings", "score no-returns as z = max_range with p_max (else drop them)", [](MclConfig& c) -> bool& { return c.sensor.use_max_readings; });
    d("sensor.mount_x_m", "m", "LIDAR position in the robot frame, forward", [](MclConfig& c) -> double& { return c.sensor.mount_x_m; });
    d("sensor.mount_y_m", "m", "LIDAR position in the robot frame, left", [](MclConfig& c) -> double& { return c.sensor.mount_y_m; });
    d("sensor.mount_yaw_deg", "deg", "LIDAR heading in the robot frame, counter-clockwise", [](MclConfig& c) -> double& { return c.sensor.mount_yaw_rad; }, kDeg);
    d("sensor.likelihood_exponent", "1", "tempering: weights use p(z | x)^exponent", [](MclConfig& c) -> double& { return c.sensor.likelihood_exponent; });
    d("sensor.global_sigma_hit_m", "m", "sigma_hit of the beam model until a global localization has converged", [](MclConfig& c) -> double& { return c.sensor.global_sigma_hit_m; });
    d("sensor.global_likelihood_exponent", "1", "likelihood exponent until a global localization has converged", [](MclConfig& c) -> double& { return c.sensor.global_likelihood_exponent; });
    d("sensor.field_max_distance_m", "m", "likelihood field: distances are clamped to this", [](MclConfig& c) -> double& { return c.sensor.field_max_distance_m; });
    i("particles.count", "count", "particles (fixed count; initial count with KLD)", [](MclConfig& c) -> int& { return c.particles.count; });
    b("particles.kld", "adapt the particle count by KLD-sampling", [](MclConfig& c) -> bool& { return c.particles.kld; });
    i("particles.min_count", "count", "KLD: fewest particles", [](MclConfig& c) -> int& { return c.particles.min_count; });
    i("particles.max_count", "count", "KLD: most particles (the preallocated capacity)", [](MclConfig& c) -> int& { return c.particles.max_count; });
    d("particles.kld_epsilon", "1", "KLD: bound on the K-L divergence", [](MclConfig& c) -> double& { return c.particles.kld_epsilon; });
    d("particles.kld_delta", "1", "KLD: probability that the bound is exceeded", [](MclConfig& c) -> double& { return c.particles.kld_delta; });
    d("particles.kld_bin_xy_m", "m", "KLD: histogram bin size in x and y", [](MclConfig& c) -> double& { return c.particles.kld_bin_xy_m; });
    d("particles.kld_bin_theta_deg", "deg", "KLD: histogram bin size in heading", [](MclConfig& c) -> double& { return c.particles.kld_bin_theta_rad; }, kDeg);
    e("resampling.method", "systematic | multinomial", enum_spec<ResamplerKind>({"systematic", "multinomial"}, [](MclConfig& c) -> ResamplerKind& { return c.resampling.method; }));
    d("resampling.neff_fraction", "1", "resample when N_eff < neff_fraction * N", [](MclConfig& c) -> double& { return c.resampling.neff_fraction; });
    i("resampling.interval", "updates", "consider resampling every n-th sensor update", [](MclConfig& c) -> int& { return c.resampling.interval; });
    d("recovery.alpha_slow", "1", "augmented MCL: decay of the long-term likelihood average", [](MclConfig& c) -> double& { return c.recovery.alpha_slow; });
    d("recovery.alpha_fast", "1", "augmented MCL: decay of the short-term likelihood average", [](MclConfig& c) -> double& { return c.recovery.alpha_fast; });
    b("recovery.inject", "inject uniform particles with probability max(0, 1 - w_fast / w_slow)", [](MclConfig& c) -> bool& { return c.recovery.inject; });
    d("gating.min_distance_m", "m", "motion needed before a scan updates the filter", [](MclConfig& c) -> double& { return c.gating.min_distance_m; });
    d("gating.min_angle_deg", "deg", "rotation needed before a scan updates the filter", [](MclConfig& c) -> double& { return c.gating.min_angle_rad; }, kDeg);
    d("estimate.cluster_xy_m", "m", "cluster bin size in x and y", [](MclConfig& c) -> double& { return c.estimate.cluster_xy_m; });
    d("estimate.cluster_theta_deg", "deg", "cluster bin size in heading", [](MclConfig& c) -> double& { return c.estimate.cluster_theta_rad; }, kDeg);
    d("estimate.converged_weight", "1", "global localization converged: share of the weight in the best cluster", [](MclConfig& c) -> double& { return c.estimate.converged_weight; });
    d("estimate.converged_sd_m", "m", "global localization converged: best cluster's position standard deviations below", [](MclConfig& c) -> double& { return c.estimate.converged_sd_m; });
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
          const double v = scalar_as<double>(node, source, key, "a number");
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
  set_field(config, *f, YAML::Node(std::string(assignment.substr(eq + 1))), "--set");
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

void MclConfig::validate() const {
  auto positive = [](double v, const char* key) {
    if (!(v > 0) || !std::isfinite(v))
      core::fail("config: ", key, " = ", v, ": expected a finite value > 0");
  };
  auto non_negative = [](double v, const char* key) {
    if (!(v >= 0) || !std::isfinite(v))
      core::fail("config: ", key, " = ", v, ": expected a finite value >= 0");
  };
  non_negative(motion.alpha1, "motion.alpha1");
  non_negative(motion.alpha2, "motion.alpha2");
  non_negative(motion.alpha3, "motion.alpha3");
  non_negative(motion.alpha4, "motion.alpha4");
  non_negative(motion.min_translation_for_heading_m, "motion.min_translation_for_heading_m");
  if (sensor.beams < 1 || sensor.beams > SensorConfig::kMaxBeams)
    core::fail("config: sensor.beams = ", sensor.beams, ": expected 1..", SensorConfig::kMaxBeams);
  non_negative(sensor.z_hit, "sensor.z_hit");
  non_negative(sensor.z_short, "sensor.z_short");
  non_negative(sensor.z_max, "sensor.z_max");
  non_negative(sensor.z_rand, "sensor.z_rand");
  const double sum = sensor.z_hit + sensor.z_short + sensor.z_max + sensor.z_rand;
  if (std::abs(sum - 1.0) > 1e-6)
    core::fail("config: sensor.z_hit + z_short + z_max + z_rand = ", sum, ": expected 1");
  if (!sensor.use_max_readings && sensor.z_max != 0.0)
    core::fail("config: sensor.z_max = ", sensor.z_max,
               ": expected 0 when sensor.use_max_readings is false (no-returns are dropped)");
  if (sensor.z_hit + sensor.z_rand <= 0)
    core::fail(
        "config: sensor.z_hit + z_rand must be > 0 (every reading needs a non-zero density)");
  positive(sensor.sigma_hit_m, "sensor.sigma_hit_m");
  positive(sensor.lambda_short_per_m, "sensor.lambda_short_per_m");
  non_negative(sensor.max_range_m, "sensor.max_range_m");  // 0: the table's (for_table)
  non_negative(sensor.min_range_m, "sensor.min_range_m");
  if (sensor.max_range_m > 0 && sensor.min_range_m >= sensor.max_range_m)
    core::fail("config: sensor.min_range_m = ", sensor.min_range_m,
               ": expected < sensor.max_range_m");
  if (!std::isfinite(sensor.mount_x_m) || !std::isfinite(sensor.mount_y_m) ||
      !std::isfinite(sensor.mount_yaw_rad))
    core::fail("config: sensor.mount_*: expected finite values");
  positive(sensor.field_max_distance_m, "sensor.field_max_distance_m");
  if (!(sensor.likelihood_exponent > 0 && sensor.likelihood_exponent <= 1))
    core::fail("config: sensor.likelihood_exponent = ", sensor.likelihood_exponent,
               ": expected in (0, 1]");
  constexpr int kMaxParticles = 10'000'000;
  if (particles.count < 1 || particles.count > kMaxParticles)
    core::fail("config: particles.count = ", particles.count, ": expected 1..", kMaxParticles);
  if (particles.kld) {
    if (particles.min_count < 1 || particles.min_count > particles.max_count ||
        particles.max_count > kMaxParticles)
      core::fail("config: particles.min_count = ", particles.min_count,
                 ", max_count = ", particles.max_count,
                 ": expected 1 <= min_count <= max_count <= ", kMaxParticles);
    if (particles.count < particles.min_count || particles.count > particles.max_count)
      core::fail("config: particles.count = ", particles.count,
                 ": expected within [particles.min_count, particles.max_count] when particles.kld");
    if (!(particles.kld_epsilon > 0 && particles.kld_epsilon < 1))
      core::fail("config: particles.kld_epsilon = ", particles.kld_epsilon, ": expected in (0, 1)");
    if (!(particles.kld_delta > 0 && particles.kld_delta < 1))
      core::fail("config: particles.kld_delta = ", particles.kld_delta, ": expected in (0, 1)");
    positive(particles.kld_bin_xy_m, "particles.kld_bin_xy_m");
    positive(particles.kld_bin_theta_rad, "particles.kld_bin_theta_deg");
  }
  if (!(resampling.neff_fraction > 0 && resampling.neff_fraction <= 1))
    core::fail("config: resampling.neff_fraction = ", resampling.neff_fraction,
               ": expected in (0, 1]");
  if (resampling.interval < 1)
    core::fail("config: resampling.interval = ", resampling.interval, ": expected >= 1");
  if (!(recovery.alpha_slow > 0 && recovery.alpha_fast <= 1 &&
        recovery.alpha_slow <= recovery.alpha_fast))
    core::fail("config: recovery.alpha_slow = ", recovery.alpha_slow,
               ", alpha_fast = ", recovery.alpha_fast,
               ": expected 0 < alpha_slow <= alpha_fast <= 1 (recovery.inject: false"
               " disables injection)");
  non_negative(gating.min_distance_m, "gating.min_distance_m");
  non_negative(gating.min_angle_rad, "gating.min_angle_deg");
  positive(sensor.global_sigma_hit_m, "sensor.global_sigma_hit_m");
  if (!(sensor.global_likelihood_exponent > 0 && sensor.global_likelihood_exponent <= 1))
    core::fail("config: sensor.global_likelihood_exponent = ", sensor.global_likelihood_exponent,
               ": expected in (0, 1]");
  if (!(estimate.converged_weight > 0 && estimate.converged_weight <= 1))
    core::fail("config: estimate.converged_weight = ", estimate.converged_weight,
               ": expected in (0, 1]");
  positive(estimate.converged_sd_m, "estimate.converged_sd_m");
  positive(estimate.cluster_xy_m, "estimate.cluster_xy_m");
  positive(estimate.cluster_theta_rad, "estimate.cluster_theta_deg");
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
