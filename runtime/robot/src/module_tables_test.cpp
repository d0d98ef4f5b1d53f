#include "floorcast/robot/module_tables.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "floorcast/artifacts/occupancy_grid.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::robot {
namespace {

artifacts::OccupancyGrid room(artifacts::Cell fill) {
  return artifacts::OccupancyGrid(core::GridGeometry(20, 30, 0.05), fill);
}

// floors/00/grid.h5 and a rays.h5 recording `cast_from` as its grid.
void write_module(const std::filesystem::path& floors, const artifacts::OccupancyGrid& cast_from,
                  artifacts::RayTableLayout layout = artifacts::RayTableLayout::Dense) {
  std::filesystem::create_directories(floors / "00");
  artifacts::write_grid_file(floors / "00/grid.h5", room(artifacts::Cell::Free),
                             {"test", "", "test", 0});
  artifacts::RayTableMeta m;
  m.geometry = cast_from.geometry();
  m.angles = core::AngleBins(360);
  m.grid_sha256 = cast_from.content_sha256();
  m.generator = "test";
  m.module = 0;
  m.layout = layout;
  if (layout == artifacts::RayTableLayout::Compact) m.tile_cells = 16;  // 2 x 2 tiles
  artifacts::RayTableWriter w(floors / "00/rays.h5", m,
                              std::vector<std::uint8_t>(m.geometry.cell_count(), 1));
  std::vector<std::uint16_t> v(m.entry_count(), 500);
  w.write_rows(0, m.geometry.rows(), v.data());
  w.commit();
}

TEST(ModuleTables, RefusesATableCastFromAnotherGridThanTheOneBesideIt) {
  testing::TempDir dir;
  write_module(dir / "floors", room(artifacts::Cell::Unknown));
  ModuleTables tables(ModuleTables::floors_layout(dir / "floors"), mcl::MclConfig{});
  EXPECT_THROW(tables.switch_to(0), core::StaleArtifactError);
  write_module(dir / "floors", room(artifacts::Cell::Free));
  EXPECT_NO_THROW(tables.switch_to(0));
  EXPECT_EQ(tables.current_module(), 0);
}

// A compact table whose tiles all fit the cache is decompressed when the module is opened (on
// prepare()'s thread), so that no cycle decompresses a tile on first touch.
TEST(ModuleTables, ACompactTableThatFitsTheCacheIsDecompressedWhenOpened) {
  testing::TempDir dir;
  write_module(dir / "floors", room(artifacts::Cell::Free), artifacts::RayTableLayout::Compact);
  ModuleTables tables(ModuleTables::floors_layout(dir / "floors"), mcl::MclConfig{});
  const artifacts::TileCache* tiles = tables.switch_to(0).table.view().tiles();
  ASSERT_NE(tiles, nullptr);
  ASSERT_TRUE(tiles->holds_all());
  EXPECT_EQ(tiles->stored_tiles(), 4u);
  EXPECT_EQ(tiles->loads(), 4u);
  EXPECT_EQ(tiles->checked_count(), 4u);
}

// prepare with the entry door reads the table round it ahead, in the background open.
TEST(ModuleTables, PrepareWithAnEntryReadsTheTableRoundItAhead) {
  testing::TempDir dir;
  write_module(dir / "floors", room(artifacts::Cell::Free));
  ModuleTables tables(ModuleTables::floors_layout(dir / "floors"), mcl::MclConfig{});
  tables.prepare(0, core::Vec2{0.5, 0.5});
  while (!tables.ready(0)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  // 20 x 30 cells of 360 bins: 600 cells, one checksum block, verified by the read-ahead.
  EXPECT_EQ(tables.warmed_count(), 1u);
  ModuleMap& m = tables.switch_to(0);
  EXPECT_EQ(m.table.verified_block_count(), 1u);
}

}  // namespace
}  // namespace floorcast::robot
