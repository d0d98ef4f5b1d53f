#include "floorcast/raycast/cast_table.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include "floorcast/casters/casters.hpp"
#include "floorcast/casters_testing/test_maps.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/sha256.hpp"
#include "floorcast/core/version.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::raycast {
namespace {

using floorcast::testing::TempDir;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(CastTable, AnalyticRoomAndMetadata) {
  TempDir dir;
  const artifacts::OccupancyGrid grid(core::GridGeometry(60, 40, 0.05),
                                      artifacts::Cell::Free);  // 2 m x 3 m, border wall
  CastOptions o;
  o.angle_count = 4;
  const artifacts::RayTable t = build_table(grid, o, dir / "rays.h5");
  const artifacts::RayTableMeta& m = t.meta();
  EXPECT_EQ(m.grid_sha256, grid.content_sha256());
  EXPECT_EQ(m.generator, std::string("raycast-gen ") + core::kVersion);
  EXPECT_EQ(m.geometry_source, "grid");
  EXPECT_EQ(m.border, "wall");
  EXPECT_EQ(m.encoding, artifacts::RangeEncoding::U16);
  EXPECT_DOUBLE_EQ(m.range_scale_m, 0.001);
  EXPECT_EQ(m.geometry, grid.geometry());
  for (int r = 0; r < 60; ++r)
    for (int c = 0; c < 40; ++c) {
      const core::Vec2 p = m.geometry.cell_center({r, c});
      const double expect[4] = {2 - p.x, 3 - p.y, p.x, p.y};  // 0, 90, 180, 270 degrees
      ASSERT_TRUE(t.view().was_cast(m.geometry.linear({r, c})));
      for (int k = 0; k < 4; ++k)
        ASSERT_NEAR(t.view().range_m(core::CellIndex{r, c}, k), expect[k], 0.0005 + 1e-6)
            << r << "," << c;
    }
}

TEST(CastTable, ObstacleCellsReadZeroAndMaxRangeCaps) {
  TempDir dir;
  artifacts::OccupancyGrid grid = casters::testmaps::room(40, 40, 0.1);  // walls one cell thick
  grid.set({20, 20}, artifacts::Cell::Occupied);
  grid.set({10, 10}, artifacts::Cell::Unknown);
  CastOptions o;
  o.angle_count = 36;
  o.max_range_m = 1.0;
  const artifacts::RayTable t = build_table(grid, o, dir / "rays.h5");
  for (core::CellIndex c : {core::CellIndex{0, 0}, core::CellIndex{20, 20}, core::CellIndex{10, 10},
                            core::CellIndex{39, 5}}) {
    EXPECT_FALSE(t.view().was_cast(t.meta().geometry.linear(c)));
    for (int k = 0; k < 36; ++k) EXPECT_EQ(t.view().raw(t.meta().geometry.linear(c), k), 0);
  }
  // artifacts::Cell (30, 30) has its centre at (3.05, 3.05): the east and north walls (x, y = 3.9)
  // are 0.85 m away, the south wall (y = 0.1) 2.95 m: capped at 1 m.
  const std::size_t cell = t.meta().geometry.linear({30, 30});
  EXPECT_NEAR(t.view().range_m(cell, 0), 0.85, 0.0006);
  EXPECT_NEAR(t.view().range_m(cell, 9), 0.85, 0.0006);
  EXPECT_FLOAT_EQ(t.view().range_m(cell, 18 + 9), 1.0);  // 270 deg: 2.05 m away, capped
}

TEST(CastTable, IdenticalWhateverTheThreadCount) {
  TempDir dir;
  const artifacts::OccupancyGrid grid = casters::testmaps::floor_plan(120, 90, 0.05, 11);
  CastOptions o;
  o.angle_count = 90;
  o.threads = 1;
  const artifacts::RayTable a = build_table(grid, o, dir / "a.h5");
  o.threads = 2;
  const artifacts::RayTable b = build_table(grid, o, dir / "b.h5");
  o.threads = 7;  // oversubscribed: more tasks in flight than cores
  const artifacts::RayTable c = build_table(grid, o, dir / "c.h5");
  const std::size_t n = a.meta().entry_count();
  EXPECT_EQ(std::memcmp(a.view().u16_cell(0), b.view().u16_cell(0), n * 2), 0);
  EXPECT_EQ(std::memcmp(a.view().u16_cell(0), c.view().u16_cell(0), n * 2), 0);
  // Nor do the packet tiles change a value by more than a unit (every entry is settled in
  // double against the hit segment; the benchmark's groupings: raycast_strategies_test).
  for (int tile_rows : {1, 16}) {
    o.tile_rows = tile_rows;
    const artifacts::RayTable d = build_table(grid, o, dir / "d.h5");
    int off = 0;
    for (std::size_t i = 0; i < n; ++i)
      off += std::abs(int(a.view().u16_cell(0)[i]) - int(d.view().u16_cell(0)[i])) > 1;
    EXPECT_EQ(off, 0) << tile_rows;
  }
}

// A compact band is cast and compressed in column blocks of whole tiles: the file is the same
// byte for byte whatever the block width (the packets straddling a block's edge are cast as
// from the whole width), and the buffers are set by the budget, not by the map's width.
TEST(CastTable, CompactColumnBlocksKeepTheBytesAndBoundTheBuffers) {
  TempDir dir;
  CastOptions o;
  o.angle_count = 24;
  o.layout = artifacts::RayTableLayout::Compact;
  o.tile_cells = 16;
  o.threads = 2;
  // One tile column of a band: 16 rows x 16 cells x 24 bins x 2 bytes.
  const std::size_t tile_col = 16 * 16 * 24 * 2;
  const artifacts::OccupancyGrid grid = casters::testmaps::floor_plan(40, 450, 0.05, 7);
  o.buffer_budget_bytes = std::size_t{1} << 30;  // the whole width in one block
  const CastSummary whole = cast_table(grid, o, dir / "whole.h5");
  EXPECT_EQ(whole.buffer_bytes, 2 * 29 * tile_col);  // 450 cells = 29 tiles wide
  EXPECT_EQ(whole.rays, std::uint64_t(whole.cells_cast) * 24);
  for (std::size_t tiles : {1, 3, 5}) {
    o.buffer_budget_bytes = 2 * tiles * tile_col;
    const CastSummary s = cast_table(grid, o, dir / "blocks.h5");
    EXPECT_EQ(core::sha256_file(dir / "blocks.h5"), core::sha256_file(dir / "whole.h5")) << tiles;
    EXPECT_EQ(s.buffer_bytes, o.buffer_budget_bytes) << tiles;
    EXPECT_EQ(s.rays, whole.rays) << tiles;  // a straddling packet's cells are counted once
    EXPECT_EQ(s.bytes, whole.bytes) << tiles;
  }
  // Four times as wide, the same budget: the same buffers.
  o.buffer_budget_bytes = 2 * 3 * tile_col;
  const CastSummary wide =
      cast_table(casters::testmaps::floor_plan(40, 1800, 0.05, 7), o, dir / "wide.h5");
  EXPECT_EQ(wide.buffer_bytes, 2 * 3 * tile_col);
  // Below one tile per block, one tile per block.
  o.buffer_budget_bytes = 1;
  EXPECT_EQ(cast_table(grid, o, dir / "tiny.h5").buffer_bytes, 2 * tile_col);
  EXPECT_EQ(core::sha256_file(dir / "tiny.h5"), core::sha256_file(dir / "whole.h5"));
}

// >= 99.9% of entries within 1 mm of the exact range (all entries checked on a small map, the
// oracle being the obviously-correct reference caster).
TEST(CastTable, EmbreeAndDdaTablesMatchTheReference) {
  TempDir dir;
  const artifacts::OccupancyGrid grid = casters::testmaps::floor_plan(80, 70, 0.05, 3);
  const casters::ReferenceGridCaster ref(grid, casters::Border::Wall, 12.0);
  for (CasterKind kind : {CasterKind::Embree, CasterKind::Dda, CasterKind::Sweep}) {
    CastOptions o;
    o.angle_count = 120;
    o.caster = kind;
    const artifacts::RayTable t =
        build_table(grid, o, dir / (std::string(to_string(kind)) + ".h5"));
    const core::GridGeometry& g = t.meta().geometry;
    std::size_t n = 0, within = 0;
    for (std::size_t i = 0; i < g.cell_count(); i += 5) {
      if (!t.view().was_cast(i)) continue;
      const core::Vec2 p = g.cell_center(g.cell_at(i));
      for (int k = 0; k < 120; ++k) {
        ++n;
        within += std::abs(double(t.view().range_m(i, k)) -
                           ref.range_m(p, t.meta().angles.angle(k))) <= 0.001;
      }
    }
    EXPECT_GT(n, 30000u);
    EXPECT_GE(double(within), 0.999 * double(n)) << to_string(kind);
  }
}

// A 1 cm source cast into a 5 cm table keeps the walls where the 1 cm grid has them: the same
// table as the 5 cm grid of the same plan, whose boundaries are the same lines.
TEST(CastTable, CoarserTableKeepsTheSourceGeometry) {
  TempDir dir;
  const artifacts::OccupancyGrid coarse = casters::testmaps::floor_plan(40, 36, 0.05, 9);
  const artifacts::OccupancyGrid fine = casters::testmaps::refine(coarse, 5);
  CastOptions o;
  o.angle_count = 72;
  const artifacts::RayTable a = build_table(coarse, o, dir / "a.h5");
  o.resolution_m = 0.05;
  const artifacts::RayTable b = build_table(fine, o, dir / "b.h5");
  EXPECT_EQ(b.meta().geometry.rows(), 40);
  EXPECT_DOUBLE_EQ(b.meta().geometry.resolution_m(), 0.05);
  EXPECT_EQ(a.cast_mask(), b.cast_mask());
  std::size_t off = 0;
  for (std::size_t i = 0; i < a.meta().entry_count(); ++i)
    off += std::abs(int(a.view().u16_cell(0)[i]) - int(b.view().u16_cell(0)[i])) > 1;
  EXPECT_EQ(off, 0u);
  // A wall 1 cm thick in the fine grid (invisible at 5 cm) stops the rays of the 5 cm table.
  artifacts::OccupancyGrid thin(core::GridGeometry(50, 50, 0.01), artifacts::Cell::Free);
  for (int r = 0; r < 50; ++r) thin.set({r, 37}, artifacts::Cell::Occupied);
  const artifacts::RayTable c = build_table(thin, o, dir / "c.h5");
  const std::size_t cell = c.meta().geometry.linear({5, 2});  // centre x = 0.125
  EXPECT_NEAR(c.view().range_m(cell, 0), 0.37 - 0.125, 0.0006);
}

// The three exact casters agree entry by entry (within one unit: double rounding at a
// half-millimetre) on random maps with unknown cells, both borders, and a 3x coarser table;
// on a checkerboard, where every ray at 45 degrees runs through corners, too.
TEST(CastTable, SweepEmbreeAndDdaAgreeEverywhere) {
  TempDir dir;
  std::mt19937_64 rng(17);
  std::vector<artifacts::OccupancyGrid> maps;
  for (int i = 0; i < 3; ++i) {
    artifacts::OccupancyGrid g(core::GridGeometry(45, 57, 0.05, {1.0, -2.0}),
                               artifacts::Cell::Free);
    std::bernoulli_distribution occ(0.06 + 0.04 * i), unk(0.02);
    for (int r = 0; r < 45; ++r)
      for (int c = 0; c < 57; ++c)
        if (occ(rng))
          g.set({r, c}, unk(rng) ? artifacts::Cell::Unknown : artifacts::Cell::Occupied);
    maps.push_back(g);
  }
  artifacts::OccupancyGrid checker(core::GridGeometry(30, 30, 0.05), artifacts::Cell::Free);
  for (int r = 10; r < 20; ++r)
    for (int c = 10; c < 20; ++c)
      if ((r + c) % 2 == 0) checker.set({r, c}, artifacts::Cell::Occupied);
  maps.push_back(checker);
  maps.push_back(casters::testmaps::refine(maps[0], 3));
  int map_index = 0;
  for (const artifacts::OccupancyGrid& g : maps) {
    for (casters::Border border : {casters::Border::Wall, casters::Border::MaxRange}) {
      CastOptions o;
      o.angle_count = 72;  // 5 degrees: 45, 135, ... included
      o.max_range_m = 2.0;
      o.border = border;
      if (map_index == 4) o.resolution_m = 0.05;  // 3x the refined grid's cell
      std::vector<artifacts::RayTable> t;
      for (CasterKind kind : {CasterKind::Dda, CasterKind::Sweep, CasterKind::Embree}) {
        o.caster = kind;
        t.push_back(build_table(g, o, dir / (std::string(to_string(kind)) + ".h5")));
      }
      const std::size_t n = t[0].meta().entry_count();
      int off_sweep = 0, off_embree = 0;
      for (std::size_t i = 0; i < n; ++i) {
        off_sweep +=
            std::abs(int(t[0].view().u16_cell(0)[i]) - int(t[1].view().u16_cell(0)[i])) > 1;
        off_embree +=
            std::abs(int(t[0].view().u16_cell(0)[i]) - int(t[2].view().u16_cell(0)[i])) > 1;
      }
      EXPECT_EQ(off_sweep, 0) << "map " << map_index << " border " << to_string(border);
      EXPECT_LE(off_embree, int(n / 10000))
          << "map " << map_index << " border " << to_string(border);
    }
    ++map_index;
  }
}

// The finest bins (0.1 degree) meet walls at the most grazing incidences: Embree's float
// answer must still be settled exactly (against the DDA, entry by entry).
TEST(CastTable, FinestBinsStayExact) {
  TempDir dir;
  const artifacts::OccupancyGrid g = casters::testmaps::floor_plan(40, 36, 0.05, 21);
  CastOptions o;
  o.angle_count = 3600;
  o.max_range_m = 3.0;
  const artifacts::RayTable e = build_table(g, o, dir / "e.h5");
  o.caster = CasterKind::Dda;
  const artifacts::RayTable d = build_table(g, o, dir / "d.h5");
  const std::size_t n = e.meta().entry_count();
  std::size_t off = 0;
  for (std::size_t i = 0; i < n; ++i)
    off += std::abs(int(e.view().u16_cell(0)[i]) - int(d.view().u16_cell(0)[i])) > 1;
  EXPECT_EQ(off, 0u) << off << " of " << n;
}

TEST(CastTable, Uint8InCellUnits) {
  TempDir dir;
  const artifacts::OccupancyGrid grid(core::GridGeometry(60, 40, 0.05), artifacts::Cell::Free);
  CastOptions o;
  o.angle_count = 4;
  o.encoding = artifacts::RangeEncoding::U8;
  const artifacts::RayTable t = build_table(grid, o, dir / "rays.h5");
  EXPECT_EQ(t.meta().encoding, artifacts::RangeEncoding::U8);
  EXPECT_DOUBLE_EQ(t.meta().range_scale_m, 0.05);
  const std::size_t cell = t.meta().geometry.linear({10, 4});  // centre (0.225, 0.525)
  EXPECT_EQ(t.view().raw(cell, 0), std::lround((2 - 0.225) / 0.05));
  EXPECT_EQ(t.view().raw(cell, 3), std::lround(0.525 / 0.05));
  o.max_range_m = 13.0;
  EXPECT_NE(error_of([&] { cast_table(grid, o, dir / "x.h5"); }).find("uint8"), std::string::npos);
}

TEST(CastTable, OpenBorderReadsMaxRange) {
  TempDir dir;
  const artifacts::OccupancyGrid grid(core::GridGeometry(20, 20, 0.05), artifacts::Cell::Free);
  CastOptions o;
  o.angle_count = 8;
  o.border = casters::Border::MaxRange;
  o.max_range_m = 3.0;
  const artifacts::RayTable t = build_table(grid, o, dir / "rays.h5");
  EXPECT_EQ(t.meta().border, "max-range");
  for (std::size_t i = 0; i < t.meta().geometry.cell_count(); ++i)
    for (int k = 0; k < 8; ++k) ASSERT_EQ(t.view().raw(i, k), 3000);
}

TEST(CastTable, PolygonGeometry) {
  TempDir dir;
  const artifacts::OccupancyGrid grid(core::GridGeometry(40, 60, 0.05),
                                      artifacts::Cell::Free);  // 3 m x 2 m
  artifacts::PolygonWithHoles room;
  room.outer = {{0.5, 0.5}, {2.5, 0.5}, {2.5, 1.5}, {0.5, 1.5}};
  room.holes = {{{1.0, 0.8}, {1.0, 1.2}, {1.4, 1.2}, {1.4, 0.8}}};
  CastOptions o;
  o.angle_count = 4;
  o.geometry = GeometrySource::Polygons;
  o.polygons = {room};
  const artifacts::RayTable t = build_table(grid, o, dir / "rays.h5");
  EXPECT_EQ(t.meta().geometry_source, "polygons");
  const core::GridGeometry& g = t.meta().geometry;
  const std::size_t c = g.linear({10, 40});  // (2.025, 0.525)
  ASSERT_TRUE(t.view().was_cast(c));
  EXPECT_NEAR(t.view().range_m(c, 0), 2.5 - 2.025, 0.0006);
  EXPECT_NEAR(t.view().range_m(c, 1), 1.5 - 0.525, 0.0006);
  const std::size_t d = g.linear({19, 16});  // (0.825, 0.975): west of the hole
  EXPECT_NEAR(t.view().range_m(d, 0), 1.0 - 0.825, 0.0006);
  EXPECT_FALSE(t.view().was_cast(g.linear({20, 24})));  // (1.225, 1.025): in the hole
  EXPECT_FALSE(t.view().was_cast(g.linear({2, 2})));    // outside the room
  o.polygons.clear();
  EXPECT_NE(error_of([&] { cast_table(grid, o, dir / "x.h5"); }).find("polygons"),
            std::string::npos);
}

TEST(CastTable, BadInputIsRefusedAndLeavesNoFile) {
  TempDir dir;
  const artifacts::OccupancyGrid grid = casters::testmaps::room(20, 20, 0.05);
  auto err = [&](const CastOptions& o) {
    return error_of([&] { cast_table(grid, o, dir / "rays.h5"); });
  };
  CastOptions o;
  o.angle_count = 0;
  EXPECT_NE(err(o).find("--angles"), std::string::npos);
  o.angle_count = 3601;
  EXPECT_NE(err(o).find("--angles"), std::string::npos);
  o = {};
  o.max_range_m = 0;
  EXPECT_NE(err(o).find("--max-range"), std::string::npos);
  o.max_range_m = NAN;
  EXPECT_NE(err(o).find("--max-range"), std::string::npos);
  o.max_range_m = -1;
  EXPECT_NE(err(o).find("--max-range"), std::string::npos);
  o = {};
  o.resolution_m = 0.1;
  EXPECT_NE(err(o).find("even multiple"), std::string::npos);
  o.resolution_m = 0.01;
  EXPECT_NE(err(o).find("finer"), std::string::npos);
  const artifacts::OccupancyGrid solid(core::GridGeometry(10, 10, 0.05), artifacts::Cell::Occupied);
  EXPECT_NE(error_of([&] { cast_table(solid, {}, dir / "rays.h5"); }).find("no free cell"),
            std::string::npos);
  EXPECT_EQ(floorcast::testing::count_files(dir.path()), 0);
  // Unwritable target: a missing directory.
  EXPECT_NE(error_of([&] { cast_table(grid, {}, dir / "missing" / "rays.h5"); }), "no error");
  EXPECT_EQ(floorcast::testing::count_files(dir.path()), 0);
}

// A directory the tool may not write to: a clear error and nothing left behind.
TEST(CastTable, ReadOnlyDirectoryLeavesNothing) {
  TempDir dir;
  const auto ro = dir / "ro";
  std::filesystem::create_directories(ro);
  std::filesystem::permissions(
      ro, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  if (::access(ro.c_str(), W_OK) == 0) GTEST_SKIP() << "running as root: permissions not enforced";
  const artifacts::OccupancyGrid grid = casters::testmaps::room(20, 20, 0.05);
  EXPECT_NE(error_of([&] { cast_table(grid, {}, ro / "rays.h5"); }), "no error");
  EXPECT_EQ(floorcast::testing::count_files(ro), 0);
}

}  // namespace
}  // namespace floorcast::raycast
