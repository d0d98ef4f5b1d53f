// The filter allocates nothing per update: every operator new in this test binary is counted,
// and a run of updates (motion, beam model, clustering, KLD resampling with injection) must not
// move the counter.
#include <gtest/gtest.h>

#include <numbers>

#include "filter_fixture.hpp"
#include "floorcast/testing/allocations.hpp"

namespace floorcast::mcl {
namespace {

TEST(Allocation, UpdateAllocatesNothing) {
  const auto& w = testing::room_world();
  for (const char* model : {"beam", "likelihood_field"}) {
    MclConfig c;
    apply_config_override(c, std::string("sensor.model=") + model);
    c.particles.kld = true;
    c.particles.min_count = 300;
    c.particles.max_count = 3000;
    c.particles.count = 300;
    c.gating.min_distance_m = 0;
    c.gating.min_angle_rad = 0;
    ParticleFilter f(c, w.table.view);
    f.init_global();
    const auto truth = testing::room_drive();
    Rng rng(1);
    std::vector<std::vector<float>> scans;
    for (const auto& p : truth)
      scans.push_back(
          testing::simulate_scan(w.grid, p, {}, 360, 0.0, std::numbers::pi / 180, 12.0, 0.02, rng));
    const long before = floorcast::testing::allocation_count();
    for (std::size_t i = 0; i < truth.size(); ++i)
      f.update(truth[i], ScanView{0.0, std::numbers::pi / 180, scans[i]});
    EXPECT_EQ(floorcast::testing::allocation_count() - before, 0) << model;
  }
}

}  // namespace
}  // namespace floorcast::mcl
