// The Embree table against the reference caster on real building maps from the shared datasets
// (skipped with a message where they are absent).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "floorcast/raycast/cast_table.hpp"
#include "floorcast/raycast/verify.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::raycast {
namespace {

// A minimal binary PGM (P5, maxval 255) reader with ROS map_server's trinary rule
// (occupancy = (255 - v) / 255; > 0.65 occupied, < 0.196 free, else unknown); image row 0 is the
// top, grid row 0 the bottom.
artifacts::OccupancyGrid read_pgm(const std::filesystem::path& path, double res) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  in >> magic;
  auto next_int = [&] {
    in >> std::ws;
    while (in.peek() == '#') {
      std::string line;
      std::getline(in, line);
      in >> std::ws;
    }
    int v = 0;
    in >> v;
    return v;
  };
  const int w = next_int(), h = next_int(), maxval = next_int();
  in.get();
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(maxval, 255);
  std::vector<unsigned char> px(std::size_t(w) * std::size_t(h));
  in.read(reinterpret_cast<char*>(px.data()), std::streamsize(px.size()));
  artifacts::OccupancyGrid g(core::GridGeometry(h, w, res));
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const double occ =
          (255.0 - px[std::size_t(h - 1 - r) * std::size_t(w) + std::size_t(c)]) / 255.0;
      g.set({r, c}, occ > 0.65 ? artifacts::Cell::Occupied
                               : (occ < 0.196 ? artifacts::Cell::Free : artifacts::Cell::Unknown));
    }
  return g;
}

void check_map(const std::filesystem::path& pgm, double res, double max_range_m) {
  floorcast::testing::TempDir dir;
  const artifacts::OccupancyGrid grid = read_pgm(pgm, res);
  ASSERT_GT(grid.count(artifacts::Cell::Free), 1000u);
  CastOptions o;
  o.angle_count = 12;  // 30 degrees: every cell, few bins, keeps the test fast
  o.max_range_m = max_range_m;
  const artifacts::RayTable t = build_table(grid, o, dir / "rays.h5");
  VerifyOptions vo;
  vo.samples = 1500;
  const VerifyReport r = verify_table(t, grid, {}, vo);
  EXPECT_TRUE(r.passed()) << r.text();
}

TEST(RealMaps, WillowGarage) {
  FLOORCAST_DATASET_OR_SKIP(pgm, "maps/real/willow-full-0.05.pgm");
  check_map(pgm, 0.05, 12.0);
}

TEST(RealMaps, TurtlebotOffice) {
  FLOORCAST_DATASET_OR_SKIP(pgm, "maps/real/turtlebot3_map_office.pgm");
  check_map(pgm, 0.011611161, 5.0);
}

}  // namespace
}  // namespace floorcast::raycast
