#include "floorcast/raycast/cli.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <sstream>
#include <thread>
#include <vector>

#include "floorcast/artifacts/navmesh.hpp"
#include "floorcast/artifacts/ray_table.hpp"
#include "floorcast/casters_testing/test_maps.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/core/sha256.hpp"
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
  fails({"--grid", grid(), "--max-range", "90deg", "--out", rays()},
        "--max-range: unknown length unit 'deg': expected mm, cm or m");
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

// Values that used to be accepted with exit 0 and produced nonsense (issue 16).
TEST_F(Cli, AbsurdValuesAreRefusedWithTheValidRange) {
  auto fails = [&](std::vector<std::string> args, const std::string& needle) {
    const Outcome r = run(std::move(args));
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
  };
  // An all-zero table that verify called PASS.
  fails({"--grid", grid(), "--max-range", "1e-300", "--out", rays()}, "0.01 .. 1000 m");
  fails({"--grid", grid(), "--max-range", "2000", "--out", rays()}, "0.01 .. 1000 m");
  // uint8 at 5 cm: 0.06 m is one unit.
  fails({"--grid", grid(), "--encoding", "uint8", "--max-range", "6cm", "--out", rays()},
        "less than two stored units");
  // 0 used to mean the grid's resolution silently.
  fails({"--grid", grid(), "--res", "0", "--out", rays()}, "--res: 0 m is outside");
  fails({"--grid", grid(), "--res", "1e-40", "--out", rays()}, "0.001 .. 10 m");
  // The output over the input destroyed it.
  const std::string before = floorcast::testing::read_text(grid());
  fails({"--grid", grid(), "--out", grid()}, "would destroy the input");
  fails({"--grid", grid(), "--out", (dir / "." / "grid.h5").string()}, "would destroy the input");
  EXPECT_EQ(floorcast::testing::read_text(grid()), before);
  EXPECT_EQ(floorcast::testing::count_files(dir.path()), 1);  // grid.h5 only
  ASSERT_EQ(run({"--grid", grid(), "--angles", "8", "--out", rays()}).code, 0);
  fails({"verify", rays(), "--samples", "0"}, "--samples 0 is out of range: expected 1 .. ");
  fails({"plot", rays(), "--cell", "10,10", "--out", rays()}, "would destroy the input");
}

TEST_F(Cli, VerifyChecksEveryBlockChecksum) {
  ASSERT_EQ(run({"--grid", grid(), "--angles", "8", "--layout", "dense", "--out", rays()}).code, 0);
  // One flipped bit in the last cell's ranges: no sample need hit it.
  {
    const hid_t f = H5Fopen(rays().c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, "/ranges", H5P_DEFAULT);
    std::vector<std::uint16_t> v(60 * 50 * 8);
    H5Dread(d, H5T_NATIVE_UINT16, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    v.back() ^= 1;
    H5Dwrite(d, H5T_NATIVE_UINT16, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(d);
    H5Fclose(f);
  }
  const Outcome v = run({"verify", rays(), "--samples", "1"});
  EXPECT_EQ(v.code, 1);
  EXPECT_NE(v.err.find("do not match their CRC-32C"), std::string::npos) << v.err;
}

// Both layouts hold the same ranges; verify and plot read either; verify reads every tile.
TEST_F(Cli, CompactIsTheDefaultAndHoldsTheDenseRanges) {
  const std::string dense = (dir / "dense.h5").string();
  const Outcome c = run({"--grid", grid(), "--angles", "90", "--out", rays()});
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("compact"), std::string::npos) << c.out;
  ASSERT_EQ(run({"--grid", grid(), "--angles", "90", "--layout", "dense", "--out", dense}).code, 0);
  const artifacts::RayTable a = artifacts::RayTable::open(rays()),
                            b = artifacts::RayTable::open(dense);
  EXPECT_EQ(a.meta().layout, artifacts::RayTableLayout::Compact);
  EXPECT_EQ(a.meta().tile_cells, artifacts::kRaysTileCells);
  EXPECT_EQ(b.meta().layout, artifacts::RayTableLayout::Dense);
  ASSERT_EQ(a.cast_mask(), b.cast_mask());
  for (std::size_t cell = 0; cell < a.meta().geometry.cell_count(); ++cell)
    for (int k = 0; k < 90; ++k) ASSERT_EQ(a.view().raw(cell, k), b.view().raw(cell, k)) << cell;
  const Outcome v = run({"verify", rays(), "--samples", "2000"});
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  const auto png = (dir / "rays.png").string();
  EXPECT_EQ(run({"plot", rays(), "--cell", "20,25", "--out", png}).code, 0);
  EXPECT_EQ(run({"--grid", grid(), "--layout", "sparse", "--out", rays()}).code, 1);
  // A flipped byte in the one stored tile: verify fails whichever entries it samples.
  const auto e = a.tiles()->extents()[0];
  ASSERT_GT(e.bytes, 0u);
  {
    std::string bytes = core::read_file(rays());
    bytes[e.offset + e.bytes / 2] ^= 0x20;
    FILE* f = std::fopen(rays().c_str(), "wb");
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
  }
  const Outcome bad = run({"verify", rays(), "--samples", "1"});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("tile 0"), std::string::npos) << bad.err;
}

// `mpirun -np 2 raycast-gen ...` (re-executed as raycast-gen-mpi: ranks cast alternate bands of
// tiles, rank 0 writes) gives the one-process file byte for byte. About 3 s, mostly mpirun.
TEST_F(Cli, MpiRunWithTwoRanksWritesTheSameBytes) {
#ifndef RAYCAST_GEN_MPI
  GTEST_SKIP() << "raycast-gen-mpi not built (no MPI found at configure time)";
#else
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "mpirun is not installed (Debian: openmpi-bin)";
  // A map of three bands of 64-row tiles (rows 0..191), so both ranks cast some.
  artifacts::write_grid_file(dir / "big.h5", casters::testmaps::floor_plan(150, 190, 0.05, 5),
                             {"test", "", "test", 3});
  const std::string one = (dir / "one.h5").string(), two = (dir / "two.h5").string();
  // --buffer-mib 0.25: one 64 x 64 x 16 tile per column block, so the ranks cast and send
  // every band in three blocks.
  const std::string args =
      " --grid " + (dir / "big.h5").string() + " --angles 16 --threads 1 --buffer-mib 0.25";
  ASSERT_EQ(
      std::system((std::string(RAYCAST_GEN_EXE) + args + " --out " + one + " > /dev/null").c_str()),
      0);
  const std::string mpi =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
      "OMPI_MCA_rmaps_base_oversubscribe=1 mpirun -np 2 --oversubscribe " +
      std::string(RAYCAST_GEN_EXE) + args + " --out " + two + " > " + (dir / "mpi.txt").string() +
      " 2>&1";
  ASSERT_EQ(std::system(mpi.c_str()), 0) << floorcast::testing::read_text(dir / "mpi.txt");
  EXPECT_NE(floorcast::testing::read_text(dir / "mpi.txt").find("compact"), std::string::npos);
  EXPECT_EQ(core::sha256_file(one), core::sha256_file(two));
  // And the same bytes as one process casting whole bands.
  const std::string whole = (dir / "whole.h5").string();
  ASSERT_EQ(std::system((std::string(RAYCAST_GEN_EXE) + " --grid " + (dir / "big.h5").string() +
                         " --angles 16 --threads 1 --out " + whole + " > /dev/null")
                            .c_str()),
            0);
  EXPECT_EQ(core::sha256_file(whole), core::sha256_file(two));
  const artifacts::RayTable t = artifacts::RayTable::open(two);
  EXPECT_EQ(t.tiles()->tile_count(), 3u * 3u);
#endif
}

// The real binary, as a user runs it.
struct Proc {
  int code = -1, signal = 0;
  std::string err;
};

TEST_F(Cli, DiskFullIsOneLineNamingTheFile) {
  // A file size limit stands in for a full disk: writes fail the same way (EFBIG instead of
  // ENOSPC), with HDF5's 40-odd lines of error stack behind them.
  const std::string err = (dir / "err.txt").string();
  const std::string cmd = "trap '' XFSZ; ulimit -f 64; exec " + std::string(RAYCAST_GEN_EXE) +
                          " --grid " + grid() + " --layout dense --out " + rays() + " 2>" + err;
  const int status = std::system(("sh -c \"" + cmd + "\"").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);
  const std::string text = floorcast::testing::read_text(err);
  EXPECT_EQ(text.find('\n'), text.size() - 1) << "one line: " << text;
  EXPECT_NE(text.find(rays()), std::string::npos) << text;
  EXPECT_NE(text.find("File too large"), std::string::npos) << text;
  EXPECT_EQ(text.find("HDF5-DIAG"), std::string::npos) << text;
  EXPECT_EQ(floorcast::testing::count_files(dir.path()), 2);  // grid.h5 and err.txt
}

TEST(CliSignals, InterruptedCastLeavesNoTemporary) {
  floorcast::testing::TempDir dir;
  // Big enough to take a few seconds: 400 x 400 cells, 360 bins.
  artifacts::write_grid_file(dir / "grid.h5", casters::testmaps::floor_plan(400, 400, 0.05, 4),
                             {"test", "", "test", 3});
  for (int sig : {SIGINT, SIGTERM}) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::execl(RAYCAST_GEN_EXE, RAYCAST_GEN_EXE, "--grid", (dir / "grid.h5").c_str(), "--out",
              (dir / "rays.h5").c_str(), "--threads", "1", static_cast<char*>(nullptr));
      std::_Exit(127);
    }
    ASSERT_GT(pid, 0);
    // Wait for the temporary to appear (the cast has started writing).
    bool seen = false;
    for (int i = 0; i < 2000 && !seen; ++i) {
      for (const auto& e : std::filesystem::directory_iterator(dir.path()))
        seen |= e.path().filename().string().find("rays.h5.tmp.") == 0;
      if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(seen);
    ASSERT_EQ(::kill(pid, sig), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_EQ(floorcast::testing::count_files(dir.path()), 1) << "left: rays.h5.tmp.*";
  }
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
  mesh.vertices = room.outer;
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  mesh.adjacency = {{-1, -1, 1}, {0, -1, -1}};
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
