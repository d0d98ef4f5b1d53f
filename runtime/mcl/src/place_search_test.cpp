#include "floorcast/mcl/place_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "filter_fixture.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/mcl/particle_filter.hpp"
#include "floorcast/mcl_testing/test_table.hpp"

namespace floorcast::mcl {
namespace {

using testing::InMemoryTable;
using testing::SyntheticGrid;

constexpr double kDeg = M_PI / 180.0;

// A corridor of offices as in the campus's module 01, 30 m x 8 m at 10 cm: a 1.5 m corridor
// along x, offices above at a 2.5 m period and below at 2.9 m, each with a 0.9 m door. Away from
// the corridor's ends one scan tells the places apart only through the doors.
SyntheticGrid office_corridor() {
  const double res = 0.1;
  SyntheticGrid g(80, 300, res);
  g.border();
  const auto row = [&](double y) { return int(std::lround(y / res)); };
  const auto col = [&](double x) { return int(std::lround(x / res)); };
  const auto side = [&](double wall_y, double y0, double y1, double period, double door_off) {
    // The corridor wall with one door per office, and the partitions between offices.
    for (double x0 = 0; x0 < 30.0; x0 += period) {
      const int d0 = col(x0 + door_off), d1 = col(x0 + door_off + 0.9);
      for (int c = col(x0); c < std::min(col(x0 + period), 300); ++c)
        if (c < d0 || c >= d1) g.set(row(wall_y), c);
      if (x0 > 0) g.box(row(y0), col(x0), row(y1), col(x0));
    }
  };
  side(5.0, 5.0, 7.9, 2.5, 0.8);
  side(3.5, 0.1, 3.5, 2.9, 1.1);
  return g;
}

struct CorridorWorld {
  SyntheticGrid grid = office_corridor();
  InMemoryTable table{grid, 360, 12.0};
};
const CorridorWorld& corridor() {
  static const CorridorWorld* w = new CorridorWorld();
  return *w;
}

MclConfig corridor_config() {
  MclConfig c;
  c.sensor.max_range_m = 12.0;
  c.particles.kld = true;
  c.particles.max_count = 4000;
  c.seed = 3;
  return c.for_table(12.0);
}

double heading_error(double a, double b) { return std::abs(core::wrap_angle(a - b)); }

// The slow reference, one pose at a time as the model reads: the LIDAR at a lattice cell's
// centre facing a table bin, each beam's expected range from the table in its map-frame
// direction (RangeSource::range_m), rounded to the search's 2 cm lattice, its density by the
// book's formulas (beam_density) with the global sigma; candidates sorted and suppressed by
// the rule as it reads.
std::vector<PlaceHypothesis> reference_search(const artifacts::RayTableView& table,
                                              const SelectedBeams& beams, SensorConfig sensor,
                                              const PlaceSearchConfig& config) {
  sensor.sigma_hit_m = sensor.global_sigma_hit_m;
  const core::GridGeometry& g = table.geometry();
  const int stride = std::max(1, int(std::lround(config.stride_m / g.resolution_m())));
  const double step = PlaceSearch::kStepM;
  const auto score = [&](core::Vec2 laser, double heading) {
    double sum = 0;
    for (int j = 0; j < beams.count; ++j) {
      const double z_star = table.range_m(laser, heading + beams.bearing_rad[std::size_t(j)]);
      const double z_lattice = std::min(std::round(z_star / step) * step, table.max_range_m());
      const double z =
          beams.is_max[std::size_t(j)] ? sensor.max_range_m : beams.range_m[std::size_t(j)];
      sum += std::log(std::max(beam_density(z, z_lattice, sensor), 1e-300));
    }
    return sum;
  };
  std::vector<PlaceHypothesis> all;
  for (int r = stride / 2; r < g.rows(); r += stride)
    for (int c = stride / 2; c < g.cols(); c += stride) {
      if (!table.was_cast(g.linear({r, c}))) continue;
      const core::Vec2 laser = g.cell_center({r, c});
      std::vector<PlaceHypothesis> cell;
      for (int k = 0; k < table.angles().count(); ++k) {
        const double t = core::wrap_angle(table.angles().angle(k));
        const core::Pose2 robot = core::Pose2{laser.x, laser.y, t}.compose(
            core::Pose2{-sensor.mount_x_m, -sensor.mount_y_m, 0});
        cell.push_back({robot, score(laser, t)});
      }
      const auto best = *std::max_element(cell.begin(), cell.end(), [](auto& a, auto& b) {
        return a.log_likelihood < b.log_likelihood;
      });
      all.push_back(best);
      const PlaceHypothesis* second = nullptr;
      for (const auto& h : cell)
        // "At least the separation", to within rounding: bins 20 apart are 20 degrees apart.
        if (heading_error(h.pose.theta, best.pose.theta) >= config.separation_rad - 1e-9 &&
            (!second || h.log_likelihood > second->log_likelihood))
          second = &h;
      if (second) all.push_back(*second);
    }
  std::stable_sort(all.begin(), all.end(),
                   [](auto& a, auto& b) { return a.log_likelihood > b.log_likelihood; });
  std::vector<PlaceHypothesis> kept;
  for (const auto& h : all) {
    if (int(kept.size()) == config.hypotheses) break;
    bool near = false;
    for (const auto& k : kept)
      near = near || (std::hypot(k.pose.x - h.pose.x, k.pose.y - h.pose.y) < config.separation_m &&
                      heading_error(k.pose.theta, h.pose.theta) < config.separation_rad);
    if (!near) kept.push_back(h);
  }
  return kept;
}

ScanView view(const std::vector<float>& ranges) {
  return {0.0, 2 * M_PI / double(ranges.size()), ranges};
}

TEST(PlaceSearch, MatchesTheOnePoseAtATimeReference) {
  const auto& w = testing::room_world();
  MclConfig config = corridor_config();
  config.sensor.mount_x_m = 0.12;  // a LIDAR ahead of and left of the robot's centre
  config.sensor.mount_y_m = 0.05;
  Rng rng(5);
  const core::Pose2 truth{2.3, 0.7, 0.6};  // room corner frame (3.3, 2.7)
  const auto ranges = testing::simulate_scan(w.grid, truth, {0.12, 0.05, 0}, 360, 0.0,
                                             2 * M_PI / 360, 12.0, 0.02, rng);
  SelectedBeams beams(config.sensor.beams);
  select_beams(view(ranges), config.sensor, beams);
  ASSERT_EQ(beams.count, config.sensor.beams);
  PlaceSearchConfig sc;
  sc.stride_m = 0.3;
  sc.hypotheses = 20;
  PlaceSearch search(sc);
  const auto fast = search.run(w.table.view, beams, config.sensor);
  const auto slow = reference_search(w.table.view, beams, config.sensor, sc);
  ASSERT_EQ(fast.size(), slow.size());
  // Tolerance: the search sums float terms into a float score (|score| < 1000: 1e-3 covers
  // the rounding of 36 terms and of the sum); poses are compared where the ranking is not a
  // near-tie that rounding may swap.
  std::size_t compared = 0;
  for (std::size_t i = 0; i < fast.size(); ++i) {
    EXPECT_NEAR(fast[i].log_likelihood, slow[i].log_likelihood, 1e-3) << i;
    const bool tie =
        (i > 0 && slow[i - 1].log_likelihood - slow[i].log_likelihood < 2e-3) ||
        (i + 1 < slow.size() && slow[i].log_likelihood - slow[i + 1].log_likelihood < 2e-3);
    if (tie) continue;
    ++compared;
    EXPECT_NEAR(fast[i].pose.x, slow[i].pose.x, 1e-9) << i;
    EXPECT_NEAR(fast[i].pose.y, slow[i].pose.y, 1e-9) << i;
    EXPECT_NEAR(heading_error(fast[i].pose.theta, slow[i].pose.theta), 0, 1e-9) << i;
  }
  EXPECT_GE(compared, fast.size() / 2);
  EXPECT_GT(search.scored(), 100000u);
  // The best is the truth to within the lattice: 0.3 m stride, 1 degree bins.
  EXPECT_LT(std::hypot(fast[0].pose.x - truth.x, fast[0].pose.y - truth.y), 0.25);
  EXPECT_LT(heading_error(fast[0].pose.theta, truth.theta), 3 * kDeg);
}

TEST(PlaceSearch, KeptPosesAreSeparated) {
  const auto& w = testing::room_world();
  const MclConfig config = corridor_config();
  Rng rng(6);
  const auto ranges = testing::simulate_scan(w.grid, {5.5, 0.5, -2.0}, {}, 360, 0.0, 2 * M_PI / 360,
                                             12.0, 0.02, rng);
  SelectedBeams beams(config.sensor.beams);
  select_beams(view(ranges), config.sensor, beams);
  ASSERT_EQ(beams.count, config.sensor.beams);
  PlaceSearch search({});
  const auto kept = search.run(w.table.view, beams, config.sensor);
  ASSERT_EQ(int(kept.size()), search.config().hypotheses);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    if (i > 0) {
      EXPECT_GE(kept[i - 1].log_likelihood, kept[i].log_likelihood);
    }
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_TRUE(std::hypot(kept[i].pose.x - kept[j].pose.x, kept[i].pose.y - kept[j].pose.y) >=
                      search.config().separation_m ||
                  heading_error(kept[i].pose.theta, kept[j].pose.theta) >=
                      search.config().separation_rad)
          << i << " and " << j;
  }
}

// Turns the robot on the spot at `truth` for `updates` scans after the filter was initialised,
// as the robot does while it relocalizes, and returns the estimate.
Estimate turn_on_the_spot(ParticleFilter& f, const CorridorWorld& w, core::Pose2 truth, int updates,
                          Rng& rng) {
  core::Pose2 odo{0, 0, 0};
  for (int u = 0; u < updates; ++u) {
    const auto ranges =
        testing::simulate_scan(w.grid, truth, {}, 360, 0.0, 2 * M_PI / 360, 12.0, 0.02, rng);
    f.update(odo, view(ranges));
    truth.theta = core::wrap_angle(truth.theta + 0.2);
    odo.theta = core::wrap_angle(odo.theta + 0.2);
  }
  return f.estimate();
}

// In the corridor of offices, seeded by the search, the filter finds the robot at each of five
// places within 12 scans of turning on the spot. The test also runs a uniform cloud of the same
// 4000 particles (init_global()) from the same places and seeds and prints how many it found,
// the comparison docs/mcl.md quotes (2 of 5 with the current defaults); not asserted: it is the
// uniform start's luck, not the search, that it measures.
TEST(PlaceSearch, FindsTheRobotInACorridorOfLookAlikeOffices) {
  const CorridorWorld& w = corridor();
  const core::Pose2 places[] = {
      {12.0, 4.25, 0.0}, {17.3, 4.2, M_PI}, {8.6, 4.3, 1.2}, {20.4, 4.25, -0.3}, {14.9, 4.3, 2.5}};
  const auto found = [&](const core::Pose2& truth, bool seeded) {
    Rng rng(11);
    ParticleFilter f(corridor_config(), w.table.view);
    PlaceSearch search({});
    const auto ranges =
        testing::simulate_scan(w.grid, truth, {}, 360, 0.0, 2 * M_PI / 360, 12.0, 0.02, rng);
    if (seeded) {
      EXPECT_FALSE(f.init_global(view(ranges), search).empty());
    } else {
      f.init_global();
    }
    EXPECT_TRUE(f.global_mode());
    EXPECT_EQ(f.size(), corridor_config().particles.max_count);
    const Estimate e = turn_on_the_spot(f, w, truth, 12, rng);
    const bool right =
        std::hypot(e.pose.x - truth.x, e.pose.y - truth.y) < 0.3 &&
        heading_error(e.pose.theta, core::wrap_angle(truth.theta + 11 * 0.2)) < 5 * kDeg;
    if (seeded) {
      EXPECT_TRUE(right) << "truth " << truth.x << ", " << truth.y << ": estimate " << e.pose.x
                         << ", " << e.pose.y << ", " << e.pose.theta;
    }
    return right;
  };
  int seeded_right = 0, uniform_right = 0;
  for (const core::Pose2& truth : places) {
    seeded_right += found(truth, true);
    uniform_right += found(truth, false);
  }
  EXPECT_EQ(seeded_right, 5);
  std::printf("found at %d of 5 places seeded by the search, %d of 5 from a uniform cloud\n",
              seeded_right, uniform_right);
}

TEST(PlaceSearch, AScanWithoutUsableBeamsFallsBackToTheUniformCloud) {
  const auto& w = testing::room_world();
  ParticleFilter f(corridor_config(), w.table.view);
  PlaceSearch search({});
  const std::vector<float> none(360, 0.0f);  // every reading a no-return
  EXPECT_TRUE(f.init_global(view(none), search).empty());
  EXPECT_TRUE(f.global_mode());
  EXPECT_EQ(f.size(), corridor_config().particles.max_count);
}

TEST(PlaceSearch, RefusesAnInvalidConfiguration) {
  PlaceSearchConfig c;
  c.stride_m = 0;
  EXPECT_THROW(PlaceSearch{c}, core::Error);
  c = {};
  c.hypotheses = 0;
  EXPECT_THROW(PlaceSearch{c}, core::Error);
  c = {};
  c.separation_rad = 4.0;
  EXPECT_THROW(PlaceSearch{c}, core::Error);
}

}  // namespace
}  // namespace floorcast::mcl
