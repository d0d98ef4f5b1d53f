// The two sensor models against their formulas, and the property the filter relies on: a
// batch weighs each pose exactly as log_likelihood() weighs it alone (one loop per model).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "filter_fixture.hpp"
#include "floorcast/mcl/beam_sensor_model.hpp"
#include "floorcast/mcl/likelihood_field_model.hpp"

namespace floorcast::mcl {
namespace {

using testing::room_world;
using testing::simulate_scan;
constexpr double kDeg = std::numbers::pi / 180;

SelectedBeams beams_of(const SensorConfig& c, const std::vector<float>& ranges) {
  SelectedBeams b(c.beams);
  select_beams(ScanView{0.0, kDeg, ranges}, c, b);
  return b;
}

std::vector<core::Pose2> some_poses() {
  return {{3, 1, 0},   {2.5, 0.5, 1.0}, {1.5, 4.0, -2.5}, {7.0, 3.0, 3.1},
          {-5, -5, 0}, {3.2, 1.95, 0.5}};  // (-5, -5): off the map; (3.2, 1.95): inside a box
}

double weigh_one(const SensorModel& m, const core::Pose2& p) {
  const std::vector<double> x{p.x}, y{p.y}, t{p.theta};
  std::vector<double> l(1);
  m.weigh(PoseArrays{x, y, t}, l);
  return l[0];
}

void expect_batch_equals_single(const SensorModel& m) {
  const auto poses = some_poses();
  std::vector<double> x, y, t;
  for (const auto& p : poses) {
    x.push_back(p.x);
    y.push_back(p.y);
    t.push_back(p.theta);
  }
  std::vector<double> l(poses.size());
  const int outside = m.weigh(PoseArrays{x, y, t}, l);
  int expect_outside = 0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(l[i], m.log_likelihood(poses[i])) << i;  // bit for bit
    EXPECT_EQ(l[i], weigh_one(m, poses[i])) << i;
    const std::vector<double> xi{poses[i].x}, yi{poses[i].y}, ti{poses[i].theta};
    std::vector<double> li(1);
    expect_outside += m.weigh(PoseArrays{xi, yi, ti}, li);
  }
  EXPECT_EQ(outside, expect_outside);
  EXPECT_GE(outside, 1);  // the off-map pose at least
}

// z* from the table at the sensor's cell and nearest bin, log beam_density summed.
TEST(BeamSensorModel, MatchesTheFormulas) {
  const auto& w = room_world();
  SensorConfig c;
  c.max_range_m = 12.0;  // resolved, as the filter does against its table
  c.mount_x_m = 0.1;
  c.mount_yaw_rad = 0.2;
  // A table whose range scale is the lattice step (1 cm, shift 0): no quantisation differences.
  const testing::InMemoryTable t(w.grid, 360, 12.0, 0.01);
  BeamSensorModel m(c, t.view);
  Rng rng(8);
  std::vector<float> ranges =
      simulate_scan(w.grid, {3, 1, 0}, {0.1, 0, 0.2}, 360, 0.0, kDeg, 12.0, 0.05, rng);
  for (auto& r : ranges) r = float(std::round(double(r) * 100) / 100);  // on the 1 cm lattice
  const SelectedBeams beams = beams_of(c, ranges);
  m.prepare(beams, false);
  ASSERT_EQ(m.likelihood_table().shift(), 0);
  ASSERT_EQ(beams.count, 36);
  for (const core::Pose2 p :
       {core::Pose2{3, 1, 0}, core::Pose2{2.5, 0.5, 1.0}, core::Pose2{1.5, 4.0, -2.5}}) {
    const core::Pose2 laser = p.compose({0.1, 0, 0});
    const std::size_t lin = t.view.geometry().linear(t.view.geometry().cell_of(laser.position()));
    double slow = 0;
    for (int j = 0; j < beams.count; ++j) {
      const int k = t.view.angles().nearest(p.theta + beams.bearing_rad[std::size_t(j)]);
      slow += std::log(beam_density(beams.range_m[std::size_t(j)], t.view.range_m(lin, k), c));
    }
    EXPECT_NEAR(m.log_likelihood(p), slow, 1e-3 * beams.count) << p.x << "," << p.y;
  }
}

TEST(BeamSensorModel, GlobalModeUsesTheWiderSigma) {
  const auto& w = room_world();
  SensorConfig c;
  c.max_range_m = 12.0;  // resolved, as the filter does against its table
  BeamSensorModel m(c, w.table.view);
  Rng rng(3);
  const auto ranges = simulate_scan(w.grid, {3, 1, 0}, {}, 360, 0.0, kDeg, 12.0, 0.0, rng);
  const SelectedBeams beams = beams_of(c, ranges);
  m.prepare(beams, false);
  const double tracking = m.log_likelihood({3, 1, 0});
  m.prepare(beams, true);
  const double global = m.log_likelihood({3, 1, 0});
  // At the true pose the narrower Gaussian scores higher; the wider one is kinder elsewhere.
  EXPECT_GT(tracking, global);
  m.prepare(beams, false);
  EXPECT_EQ(m.log_likelihood({3, 1, 0}), tracking);
}

TEST(BeamSensorModel, OutsideTheFreeSpaceScoresThePenalty) {
  const auto& w = room_world();
  SensorConfig c;
  c.max_range_m = 12.0;  // resolved, as the filter does against its table
  BeamSensorModel m(c, w.table.view);
  Rng rng(3);
  const auto ranges = simulate_scan(w.grid, {3, 1, 0}, {}, 360, 0.0, kDeg, 12.0, 0.0, rng);
  const SelectedBeams beams = beams_of(c, ranges);
  m.prepare(beams, false);
  const double expect =
      beams.count * (double(m.likelihood_table().min_log_p()) - kOutsidePenaltyPerBeam);
  EXPECT_EQ(m.log_likelihood({-5, -5, 0}), expect);
  EXPECT_EQ(m.log_likelihood({3.2, 1.95, 0.5}), expect);
  EXPECT_GT(m.log_likelihood({3, 1, 0}), expect);
}

TEST(BeamSensorModel, OneLoopForBatchAndSingleU16AndU8) {
  const auto& w = room_world();
  SensorConfig c;
  c.max_range_m = 12.0;  // resolved, as the filter does against its table
  c.mount_x_m = 0.05;
  Rng rng(5);
  const auto ranges =
      simulate_scan(w.grid, {3, 1, 0}, {0.05, 0, 0}, 360, 0.0, kDeg, 12.0, 0.02, rng);
  const SelectedBeams beams = beams_of(c, ranges);
  const testing::InMemoryTable u8(w.grid, 360, 12.0, 0.05, /*as_u8=*/true);
  for (const artifacts::RayTableView* v : {&w.table.view, &u8.view}) {
    BeamSensorModel m(c, *v);
    m.prepare(beams, false);
    expect_batch_equals_single(m);
  }
}

TEST(LikelihoodFieldModel, MatchesTheFormula) {
  const auto& w = room_world();
  SensorConfig c;
  c.max_range_m = 12.0;  // resolved, as the filter does against its table
  c.model = SensorModelKind::LikelihoodField;
  c.mount_x_m = 0.1;
  LikelihoodFieldModel m(c, w.table.view);
  Rng rng(2);
  const auto ranges =
      simulate_scan(w.grid, {3, 1, 0}, {0.1, 0, 0}, 360, 0.0, kDeg, 12.0, 0.02, rng);
  const SelectedBeams beams = beams_of(c, ranges);
  m.prepare(beams, false);
  const core::GridGeometry& g = w.table.view.geometry();
  for (const core::Pose2 p : {core::Pose2{3, 1, 0}, core::Pose2{2.5, 0.5, 1.0}}) {
    const core::Pose2 laser = p.compose({0.1, 0, 0});
    double slow = 0;
    for (int j = 0; j < beams.count; ++j) {
      const auto k = std::size_t(j);
      if (beams.is_max[k]) continue;
      // The end point: the reading along its robot-frame bearing, from the LIDAR's position.
      const core::Vec2 e = laser.transform({beams.range_m[k] * std::cos(beams.bearing_rad[k]),
                                            beams.range_m[k] * std::sin(beams.bearing_rad[k])});
      const core::CellIndex ci = g.cell_of(e);
      slow += g.contains(ci) ? double(m.field().log_p(g.linear(ci)))
                             : double(m.field().log_p_outside());
    }
    EXPECT_NEAR(m.log_likelihood(p), slow, 1e-4 * beams.count) << p.x << "," << p.y;
  }
  const double outside = beams.count * (double(m.field().log_p_outside()) - kOutsidePenaltyPerBeam);
  EXPECT_EQ(m.log_likelihood({-5, -5, 0}), outside);
}

TEST(LikelihoodFieldModel, OneLoopForBatchAndSingle) {
  const auto& w = room_world();
  SensorConfig c;
  c.max_range_m = 12.0;  // resolved, as the filter does against its table
  c.model = SensorModelKind::LikelihoodField;
  LikelihoodFieldModel m(c, w.table.view);
  Rng rng(6);
  const auto ranges = simulate_scan(w.grid, {3, 1, 0}, {}, 360, 0.0, kDeg, 12.0, 0.02, rng);
  m.prepare(beams_of(c, ranges), false);
  expect_batch_equals_single(m);
}

TEST(SensorModel, RefusesMoreBeamsThanConfigured) {
  const auto& w = room_world();
  SensorConfig c;
  c.max_range_m = 12.0;  // resolved, as the filter does against its table
  c.beams = 10;
  BeamSensorModel m(c, w.table.view);
  SensorConfig wide;
  wide.max_range_m = 12.0;
  wide.beams = 20;
  Rng rng(1);
  const auto ranges = simulate_scan(w.grid, {3, 1, 0}, {}, 360, 0.0, kDeg, 12.0, 0.0, rng);
  EXPECT_THROW(m.prepare(beams_of(wide, ranges), false), core::Error);
}

}  // namespace
}  // namespace floorcast::mcl
