// The benchmark's ray groupings (packet_strategies.hpp) cast the default's table: every entry
// within one unit (1 mm), the blocked cells read 0 when they are cast too, and a strategy is
// refused with a caster that is not Embree.
#include "packet_strategies.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>

#include "floorcast/casters_testing/test_maps.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::raycast_bench {
namespace {

TEST(PacketStrategies, EachCastsTheDefaultsTable) {
  testing::TempDir dir;
  const artifacts::OccupancyGrid grid = casters::testmaps::floor_plan(90, 70, 0.05, 11);
  rc::CastOptions o;
  o.angle_count = 72;
  const artifacts::RayTable base = rc::build_table(grid, o, dir / "base.h5");
  const std::size_t n = base.meta().entry_count();
  const std::vector<std::pair<const char*, std::shared_ptr<rc::PacketStrategy>>> strategies{
      {"angles-same-cell", std::make_shared<AnglesSameCell>()},
      {"angles-same-cell, all cells", std::make_shared<AnglesSameCell>(true)},
      {"stream", std::make_shared<Stream>()},
      {"single", std::make_shared<Single>()},
      {"clearance tiles", std::make_shared<ClearanceTiles>()}};
  for (const auto& [name, strategy] : strategies) {
    o.packets = strategy;
    const artifacts::RayTable t = rc::build_table(grid, o, dir / "t.h5");
    ASSERT_EQ(t.meta().entry_count(), n);
    int off = 0;
    for (std::size_t i = 0; i < n; ++i)
      off += std::abs(int(base.view().u16_cell(0)[i]) - int(t.view().u16_cell(0)[i])) > 1;
    EXPECT_EQ(off, 0) << name;
  }
  o.packets = std::make_shared<Single>();
  o.caster = rc::CasterKind::Dda;
  EXPECT_THROW(rc::build_table(grid, o, dir / "dda.h5"), core::Error);
}

}  // namespace
}  // namespace floorcast::raycast_bench
