#include "floorcast/mcl/config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "floorcast/core/error.hpp"

namespace floorcast::mcl {
namespace {

TEST(Config, DefaultsAreValidAndTheAppendicesChoices) {
  MclConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.particles.count, 500);
  EXPECT_EQ(c.sensor.beams, 36);
}

TEST(Config, ParsesSectionsAndDegrees) {
  const MclConfig c = parse_config_yaml(
      "motion:\n  alpha1: 0.1\n  noise: triangular\nsensor:\n  beams: 60\n  mount_yaw_deg: 90\n"
      "gating:\n  min_angle_deg: 10\nseed: 42\n",
      "test.yaml");
  EXPECT_DOUBLE_EQ(c.motion.alpha1, 0.1);
  EXPECT_EQ(c.motion.noise, MotionNoise::Triangular);
  EXPECT_EQ(c.sensor.beams, 60);
  EXPECT_NEAR(c.sensor.mount_yaw_rad, M_PI / 2, 1e-12);
  EXPECT_NEAR(c.gating.min_angle_rad, M_PI / 18, 1e-12);
  EXPECT_EQ(c.seed, 42u);
}

TEST(Config, UnknownKeyIsAnErrorNamingKeyAndLine) {
  try {
    parse_config_yaml("sensor:\n  beams: 36\n  beamz: 3\n", "x.yaml");
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.yaml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sensor.beamz"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_config_yaml("nosuch: 1\n", "x.yaml"), core::Error);
  EXPECT_THROW(parse_config_yaml("sensor:\n  beams: many\n", "x.yaml"), core::Error);
  EXPECT_THROW(parse_config_yaml("motion:\n  noise: pink\n", "x.yaml"), core::Error);
  EXPECT_THROW(parse_config_yaml("[1, 2", "x.yaml"), core::Error);
}

TEST(Config, ValidationNamesTheKey) {
  auto expect_invalid = [](const std::string& assignment, const std::string& key) {
    MclConfig c;
    apply_config_override(c, assignment);
    try {
      c.validate();
      ADD_FAILURE() << assignment << " validated";
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  expect_invalid("sensor.z_hit=0.9", "z_hit + z_short");  // sum 1.05
  expect_invalid("sensor.sigma_hit_m=0", "sensor.sigma_hit_m");
  expect_invalid("sensor.beams=0", "sensor.beams");
  {
    MclConfig c;  // no-returns dropped: z_max must be 0
    apply_config_override(c, "sensor.z_max=0.05");
    apply_config_override(c, "sensor.z_rand=0.05");
    EXPECT_THROW(c.validate(), core::Error);
  }
  expect_invalid("particles.count=0", "particles.count");
  expect_invalid("resampling.neff_fraction=1.5", "resampling.neff_fraction");
  expect_invalid("recovery.alpha_slow=0.5", "recovery.alpha_slow");
  expect_invalid("recovery.alpha_slow=0", "recovery.alpha_slow");
  expect_invalid("motion.alpha1=-1", "motion.alpha1");
  EXPECT_THROW(
      {
        MclConfig c;
        apply_config_override(c, "sensor.beams");
      },
      core::Error);
  EXPECT_THROW(
      {
        MclConfig c;
        apply_config_override(c, "nope=1");
      },
      core::Error);
}

// --set takes the unit suffixes of every tool's options on length and angle keys (issue 14);
// a bare number stays in the key's unit, and a suffix of the wrong kind is refused by name.
TEST(Config, SetTakesUnitSuffixesOnLengthAndAngleKeys) {
  MclConfig c;
  apply_config_override(c, "sensor.sigma_hit_m=7cm");
  EXPECT_DOUBLE_EQ(c.sensor.sigma_hit_m, 0.07);
  apply_config_override(c, "gating.min_distance_m=30mm");
  EXPECT_DOUBLE_EQ(c.gating.min_distance_m, 0.03);
  apply_config_override(c, "sensor.max_range_m=12");
  EXPECT_DOUBLE_EQ(c.sensor.max_range_m, 12.0);
  apply_config_override(c, "gating.min_angle_deg=10deg");
  EXPECT_NEAR(c.gating.min_angle_rad, 10 * std::numbers::pi / 180, 1e-15);
  apply_config_override(c, "gating.min_angle_deg=0.1rad");
  EXPECT_NEAR(c.gating.min_angle_rad, 0.1, 1e-15);
  apply_config_override(c, "gating.min_angle_deg=4");  // bare: degrees, the key's unit
  EXPECT_NEAR(c.gating.min_angle_rad, 4 * std::numbers::pi / 180, 1e-15);
  for (const char* bad : {"sensor.sigma_hit_m=7deg", "gating.min_angle_deg=5cm",
                          "sensor.sigma_hit_m=7furlong", "sensor.sigma_hit_m=inf"}) {
    try {
      apply_config_override(c, bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const core::Error& e) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(apply_config_override(c, "sensor.beams=36deg"), core::Error);  // not a length
}

// The YAML file takes the same values as --set (issue 14): a length or angle key with a unit of
// its kind, a bare number in the key's unit; another kind is refused naming file, line and key.
// sensor.lambda_short_per_m ends in _m but is a rate per metre: it takes a bare number only.
TEST(Config, YamlLengthAndAngleKeysTakeUnits) {
  const MclConfig c = parse_config_yaml(
      "sensor:\n  sigma_hit_m: 7cm\n  mount_x_m: -50mm\n  mount_yaw_deg: 0.5rad\n"
      "  max_range_m: 12\ngating:\n  min_angle_deg: 4\n",
      "c.yaml");
  EXPECT_DOUBLE_EQ(c.sensor.sigma_hit_m, 0.07);
  EXPECT_DOUBLE_EQ(c.sensor.mount_x_m, -0.05);
  EXPECT_NEAR(c.sensor.mount_yaw_rad, 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(c.sensor.max_range_m, 12.0);
  EXPECT_NEAR(c.gating.min_angle_rad, 4 * std::numbers::pi / 180, 1e-15);
  const auto error_of = [](const std::string& yaml) {
    try {
      parse_config_yaml(yaml, "c.yaml");
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(error_of("sensor:\n  max_range_m: 30deg\n"),
            "c.yaml:2: sensor.max_range_m: '30deg' is an angle, but the key is a length in m (a "
            "bare number, or mm, cm, m)");
  EXPECT_EQ(error_of("sensor:\n  mount_yaw_deg: 3cm\n"),
            "c.yaml:2: sensor.mount_yaw_deg: '3cm' is a length, but the key is an angle in deg (a "
            "bare number, or rad, deg)");
  EXPECT_NE(error_of("sensor:\n  lambda_short_per_m: 5cm\n").find("sensor.lambda_short_per_m"),
            std::string::npos);
  MclConfig d;
  EXPECT_THROW(apply_config_override(d, "sensor.lambda_short_per_m=5cm"), core::Error);
  EXPECT_THROW(apply_config_override(d, "sensor.max_range_m=30deg"), core::Error);
}

// Every numeric key has a valid range (issue 16: a KLD bin of 0, sensor.max_range_m = 1e308,
// which became "-2147483647 entries", negative noise), given in the message, and the same rule
// applies whether the value came from a file or from --set.
TEST(Config, EveryNumericKeyHasARangeNamedInTheMessage) {
  auto message = [](const MclConfig& c) {
    try {
      c.validate();
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string("valid");
  };
  for (const auto& f : config_fields()) {
    if (f.unit == "bool" || f.unit == "enum" || f.path == "seed") continue;
    for (const char* v : {"1e308", "-1e308"}) {
      MclConfig c;
      if (f.unit == "count" || f.unit == "updates") {
        // int fields: YAML refuses 1e308 outright; the largest int is beyond every range.
        apply_config_override(c, f.path + (v[0] == '-' ? "=-2147483647" : "=2147483647"));
      } else {
        apply_config_override(c, f.path + "=" + v);
      }
      const std::string m = message(c);
      EXPECT_NE(m.find("config: " + f.path + ": "), std::string::npos) << f.path << ": " << m;
      EXPECT_NE(m.find(" range "), std::string::npos) << f.path << ": " << m;
    }
  }
  MclConfig c;
  apply_config_override(c, "particles.kld_bin_xy_m=0");
  EXPECT_EQ(message(c),
            "config: particles.kld_bin_xy_m: 0 m is outside the plausible cell size range 0.001 .. "
            "10 m");
  c = {};
  apply_config_override(c, "particles.kld_bin_theta_deg=0");
  EXPECT_NE(message(c).find("particles.kld_bin_theta_deg: 0 deg is outside the plausible bin size "
                            "range 0.1 .. 360 deg"),
            std::string::npos)
      << message(c);
  c = {};
  apply_config_override(c, "sensor.max_range_m=1e308");
  EXPECT_NE(message(c).find("sensor.max_range_m: 1e+308 m is outside the plausible maximum range "
                            "range 0 or 0.01 .. 1000 m"),
            std::string::npos)
      << message(c);
  // The YAML path reaches the same rule (and the centimetre slip is pointed out).
  EXPECT_NE(message(parse_config_yaml("sensor:\n  max_range_m: 3000\n", "x.yaml"))
                .find("config: sensor.max_range_m: 3000 m is outside the plausible maximum range "
                      "range 0 or 0.01 .. 1000 m (was it given in millimetres?"),
            std::string::npos)
      << message(parse_config_yaml("sensor:\n  max_range_m: 3000\n", "x.yaml"));
  // Limits are inclusive: the edges validate.
  c = {};
  apply_config_override(c, "particles.kld_bin_xy_m=0.001");
  apply_config_override(c, "sensor.beams=3600");
  apply_config_override(c, "sensor.max_range_m=1000");
  EXPECT_EQ(message(c), "valid");
}

TEST(Config, MotionNoiseAloneIsCheckedByTheSameRule) {
  MotionConfig m;
  EXPECT_NO_THROW(m.validate("--odometry-noise"));
  m.alpha3 = -0.01;
  try {
    m.validate("replay: --odometry-noise");
    ADD_FAILURE() << "validated";
  } catch (const core::Error& e) {
    EXPECT_STREQ(e.what(),
                 "replay: --odometry-noise alpha3: -0.01 is outside the plausible motion noise "
                 "coefficient range 0 .. 10");
  }
}

TEST(Config, YamlRoundTripsEveryField) {
  MclConfig c;
  apply_config_override(c, "motion.noise=triangular");
  apply_config_override(c, "sensor.model=likelihood_field");
  apply_config_override(c, "particles.kld=true");
  apply_config_override(c, "sensor.mount_yaw_deg=12.5");
  apply_config_override(c, "seed=123456789");
  const std::string yaml = config_to_yaml(c);
  const MclConfig back = parse_config_yaml(yaml, "printed");
  EXPECT_EQ(config_to_yaml(back), yaml);
  EXPECT_EQ(back.seed, 123456789u);
  EXPECT_EQ(back.sensor.model, SensorModelKind::LikelihoodField);
  EXPECT_NEAR(back.sensor.mount_yaw_rad, 12.5 * M_PI / 180, 1e-12);
}

// Every configuration file that ships loads and validates.
TEST(Config, ShippedConfigurationsLoad) {
  const std::filesystem::path dir =
      std::filesystem::exists("../config") ? "../config" : "runtime/config";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    EXPECT_NO_THROW(load_config_file(e.path().string()).validate()) << e.path();
  }
  EXPECT_GE(n, 3);
}

// Every parameter has its row in docs/mcl.md (meaning, unit and default are documented).
TEST(Config, EveryFieldIsDocumented) {
  std::ifstream in(std::filesystem::exists("../../docs/mcl.md") ? "../../docs/mcl.md"
                                                                : "docs/mcl.md");
  ASSERT_TRUE(in) << "docs/mcl.md not found from " << std::filesystem::current_path();
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const auto& f : config_fields())
    EXPECT_NE(doc.find("`" + f.path + "`"), std::string::npos)
        << f.path << " is not in docs/mcl.md";
}

// The sensor's max range comes from the table unless set; above the table's it is refused.
TEST(Config, MaxRangeDefaultsToTheTablesAndRefusesMore) {
  MclConfig c;
  EXPECT_EQ(c.for_table(20.0).sensor.max_range_m, 20.0);
  c.sensor.max_range_m = 8.0;
  EXPECT_EQ(c.for_table(20.0).sensor.max_range_m, 8.0);
  c.sensor.max_range_m = 30.0;
  try {
    (void)c.for_table(20.0);
    FAIL() << "30 m accepted over a 20 m table";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("30"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("20"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace floorcast::mcl
