#include "floorcast/raycast/cli.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <sstream>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/casters_testing/test_maps.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::raycast {
namespace {

using floorcast::testing::TempDir;

struct Outcome {
  int code;
  std::string out, err;
};

Outcome run(std::vector<std::string> args, bool terminal = false) {
  args.insert(args.begin(), "raycast-gen");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = run_cli(int(argv.size()), argv.data(), out, err, terminal);
  return {code, out.str(), err.str()};
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    artifacts::write_grid_file(dir / "grid.h5", casters::testmaps::floor_plan(60, 50, 0.05, 4),
                               {"test", "", "test", 3});
  }
  TempDir dir;
  std::string grid() const { return (dir / "grid.h5").string(); }
  std::string rays() const { return (dir / "rays.h5").string(); }
};

TEST_F(Cli, CastsVerifiesAndPlots) {
  const Outcome c = run(
      {"--grid", grid(), "--res", "5cm", "--angles", "90", "--max-range", "6m", "--out", rays()});
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("cells cast"), std::string::npos);
  EXPECT_NE(c.out.find("Mrays/s"), std::string::npos);
  EXPECT_NE(c.out.find("MiB"), std::string::npos);
  EXPECT_EQ(c.err, "");  // no progress when stderr is not a terminal
  const artifacts::RayTable t = artifacts::RayTable::open(rays());
  EXPECT_EQ(t.meta().module, 3);
  EXPECT_EQ(t.meta().angles.count(), 90);
  EXPECT_DOUBLE_EQ(t.meta().max_range_m, 6.0);

  const Outcome v = run({"verify", rays(), "--samples", "2000"});
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  EXPECT_NE(v.out.find("PASS"), std::string::npos);

  const auto png = (dir / "rays.png").string();
  const Outcome p = run({"plot", rays(), "--cell", "20,25", "--out", png, "--size", "300"});
  ASSERT_EQ(p.code, 0) << p.err;
  const std::string bytes = core::read_file(png);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
}

// A 1 cm source into a 5 cm table, on one thread.
TEST_F(Cli, CoarserTableFromAFineGrid) {
  artifacts::OccupancyGrid fine(core::GridGeometry(100, 80, 0.01), artifacts::Cell::Free);
  for (int r = 0; r < 100; ++r)
    fine.set({r, 61}, artifacts::Cell::Occupied);  // a 1 cm wall at x = 0.61
  artifacts::write_grid_file(dir / "fine.h5", fine, {});
  const Outcome c = run({"--grid", (dir / "fine.h5").string(), "--res", "50mm", "--angles", "4",
                         "--threads", "1", "--out", rays()});
  ASSERT_EQ(c.code, 0) << c.err;
  const artifacts::RayTable t = artifacts::RayTable::open(rays());
  EXPECT_EQ(t.meta().geometry.rows(), 20);
  EXPECT_EQ(t.meta().geometry.cols(), 16);
  EXPECT_NEAR(t.view().range_m(core::CellIndex{3, 2}, 0), 0.61 - 0.125,
              0.0006);  // centre x = 0.125
  EXPECT_EQ(run({"verify", rays(), "--grid", (dir / "fine.h5").string(), "--samples", "500"}).code,
            0);
}

TEST_F(Cli, Uint8) {
  const Outcome c =
      run({"--grid", grid(), "--encoding", "uint8", "--angles", "36", "--out", rays()});
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(artifacts::RayTable::open(rays()).meta().encoding, artifacts::RangeEncoding::U8);
  EXPECT_EQ(run({"verify", rays(), "--samples", "500"}).code, 0);
}

TEST_F(Cli, BadInputExitsOneWithAMessage) {
  auto fails = [&](std::vector<std::string> args, const std::string& needle) {
    const Outcome r = run(std::move(args));
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err.rfind("raycast-gen: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  };
  fails({"--grid", grid(), "--angles", "0", "--out", rays()}, "--angles");
  fails({"--grid", grid(), "--angles", "3601", "--out", rays()}, "--angles");
  fails({"--grid", grid(), "--max-range", "0", "--out", rays()}, "--max-range");
  fails({"--grid", grid(), "--max-range", "nan", "--out", rays()}, "--max-range");
  fails({"--grid", grid(), "--max-range", "-2m", "--out", rays()}, "--max-range");
  fails({"--grid", grid(), "--res", "10cm", "--out", rays()}, "even multiple");
  fails({"--grid", grid(), "--res", "7cm", "--out", rays()}, "integer multiple");
  fails({"--grid", grid(), "--res", "1cm", "--out", rays()}, "finer");
  fails({"--grid", grid(), "--res", "5 parsecs", "--out", rays()}, "--res");
  fails({"--grid", grid(), "--out", (dir / "no" / "rays.h5").string()}, "no");
  fails({"--grid", (dir / "missing.h5").string(), "--out", rays()}, "missing.h5");
  fails({"--grid", grid()}, "--out");
  fails({"--grid", grid(), "--border", "open", "--out", rays()}, "border");
  fails({"--grid", grid(), "--geometry", "polygons", "--out", rays()}, "--navmesh");
  fails({"--frobnicate"}, "frobnicate");
  EXPECT_EQ(floorcast::testing::count_files(dir.path()), 1);  // grid.h5 only: nothing partial
  artifacts::write_grid_file(
      dir / "solid.h5",
      artifacts::OccupancyGrid(core::GridGeometry(10, 10, 0.05), artifacts::Cell::Occupied), {});
  fails({"--grid", (dir / "solid.h5").string(), "--out", rays()}, "no free cell");
}

TEST_F(Cli, StaleTableIsRefused) {
  ASSERT_EQ(run({"--grid", grid(), "--angles", "8", "--out", rays()}).code, 0);
  // The grid changes after the table was cast.
  artifacts::write_grid_file(dir / "grid.h5", casters::testmaps::floor_plan(60, 50, 0.05, 5), {});
  const Outcome v = run({"verify", rays()});
  EXPECT_EQ(v.code, 1);
  EXPECT_NE(v.err.find("another grid"), std::string::npos) << v.err;
  const Outcome p = run({"plot", rays(), "--cell", "10,10", "--out", (dir / "x.png").string()});
  EXPECT_EQ(p.code, 1);
}

// A grid whose recorded hash is not its content's (edited behind the tool's back) is refused.
TEST_F(Cli, StaleGridHashIsRefused) {
  const hid_t f = H5Fopen(grid().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Adelete(f, "grid_sha256"), 0);
  const std::string bogus(64, 'a');
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, bogus.size());
  const hid_t sp = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(f, "grid_sha256", t, sp, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, t, bogus.data());
  H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
  H5Fclose(f);
  const Outcome c = run({"--grid", grid(), "--angles", "8", "--out", rays()});
  EXPECT_EQ(c.code, 1);
  EXPECT_NE(c.err.find("raycast-gen: "), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(rays()));
}

TEST_F(Cli, PlotRefusesBadCells) {
  ASSERT_EQ(run({"--grid", grid(), "--angles", "8", "--out", rays()}).code, 0);
  const auto png = (dir / "x.png").string();
  EXPECT_NE(run({"plot", rays(), "--cell", "500,2", "--out", png}).err.find("outside"),
            std::string::npos);
  EXPECT_NE(run({"plot", rays(), "--cell", "0,0", "--out", png}).err.find("not cast"),
            std::string::npos);
  EXPECT_NE(run({"plot", rays(), "--cell", "a,b", "--out", png}).err.find("X,Y"),
            std::string::npos);
}

TEST_F(Cli, ProgressOnATerminal) {
  const Outcome c = run({"--grid", grid(), "--angles", "36", "--out", rays()}, true);
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.err.find("100.0%"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("Mrays/s"), std::string::npos);
  EXPECT_NE(c.err.find("ETA"), std::string::npos);
}

TEST_F(Cli, PolygonGeometryFromANavmesh) {
  artifacts::NavMesh mesh;
  mesh.module = 3;
  artifacts::PolygonWithHoles room;
  room.outer = {{0.3, 0.3}, {2.2, 0.3}, {2.2, 2.7}, {0.3, 2.7}};
  mesh.free_space = {room};
  mesh.eroded = {room};
  artifacts::write_navmesh_file(dir / "navmesh.h5", mesh, {"test", "", "test"});
  const Outcome c = run({"--grid", grid(), "--geometry", "polygons", "--navmesh",
                         (dir / "navmesh.h5").string(), "--angles", "36", "--out", rays()});
  ASSERT_EQ(c.code, 0) << c.err;
  const artifacts::RayTable t = artifacts::RayTable::open(rays());
  EXPECT_EQ(t.meta().geometry_source, "polygons");
  const std::size_t cell = t.meta().geometry.linear({10, 10});  // (0.525, 0.525)
  EXPECT_NEAR(t.view().range_m(cell, 0), 2.2 - 0.525, 0.0006);
  // verify and plot find navmesh.h5 beside the table.
  const Outcome v = run({"verify", rays(), "--samples", "1000"});
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  EXPECT_EQ(run({"plot", rays(), "--cell", "10,10", "--out", (dir / "p.png").string()}).code, 0);
  EXPECT_EQ(
      run({"--grid", grid(), "--navmesh", (dir / "navmesh.h5").string(), "--out", rays()}).code, 1);
}

}  // namespace
}  // namespace floorcast::raycast
