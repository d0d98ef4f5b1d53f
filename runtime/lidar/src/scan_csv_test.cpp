#include "floorcast/lidar/scan_csv.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace floorcast::lidar {
namespace {

TEST(ScanCsv, ColumnsAndOneRevolutionAfterAnother) {
  io::Scan a, b;
  a.push(float(std::numbers::pi / 2), 1.25f, 47);
  b.push(0.0f, 0.0f, 0);
  EXPECT_EQ(scans_to_csv({a, b}),
            "scan,angle_deg,range_m,quality\n0,90.0000,1.2500,47\n1,0.0000,0.0000,0\n");
}

}  // namespace
}  // namespace floorcast::lidar
