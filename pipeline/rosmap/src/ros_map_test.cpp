#include "floorcast/rosmap/ros_map.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "floorcast/core/error.hpp"
#include "floorcast/core/file_io.hpp"
#include "floorcast/testing/testing.hpp"

namespace floorcast::rosmap {
namespace {

using floorcast::testing::TempDir;
using floorcast::testing::write_text;

const std::filesystem::path kTestdata = FLOORCAST_ROSMAP_TESTDATA;

// tiny.pgm, worked by hand from map_server's rule (occ = (255 - v) / 255, thresholds
// 0.65 / 0.196): top row 0 -> occ 1 -> 100; 60 -> 0.765 -> 100; 128 -> 0.498 -> -1;
// 200 -> 0.216 -> -1; 230 -> 0.098 -> 0; 255 -> 0 -> 0; 254 -> 0.0039 -> 0;
// 205 -> 0.19608 (just above 0.196) -> -1; 100 -> 0.608 -> -1. Map row 0 = image bottom row.
const std::vector<int> kTinyTrinary = {0, 0, -1, -1, 100, -1, -1, 0, 100, 100, 100, 100};

std::vector<int> as_ints(const RosMap& m) { return std::vector<int>(m.data.begin(), m.data.end()); }

TEST(RosMap, ReadsTinyFixtureExactly) {
  const RosMap m = load_ros_map(kTestdata / "tiny.yaml");
  EXPECT_EQ(m.width, 4);
  EXPECT_EQ(m.height, 3);
  EXPECT_DOUBLE_EQ(m.meta.resolution_m, 0.25);
  EXPECT_DOUBLE_EQ(m.meta.origin_x_m, 1.5);
  EXPECT_DOUBLE_EQ(m.meta.origin_y_m, -2.0);
  EXPECT_EQ(m.meta.image, kTestdata / "tiny.pgm");
  EXPECT_EQ(as_ints(m), kTinyTrinary);
}

TEST(RosMap, ScaleRawAndNegateModes) {
  RosMapMetadata meta = read_ros_map_yaml(kTestdata / "tiny.yaml");
  meta.mode = RosMapMode::Scale;
  // Middle values: 1 + 98 * (occ - 0.196) / (0.65 - 0.196), truncated (hand-computed):
  // 128 -> 66.2 -> 66, 200 -> 5.25 -> 5, 205 -> 1.02 -> 1, 100 -> 89.9 -> 89.
  EXPECT_EQ(as_ints(load_ros_map_image(meta)),
            (std::vector<int>{0, 0, 1, 89, 100, 66, 5, 0, 100, 100, 100, 100}));
  meta.mode = RosMapMode::Raw;
  // Raw keeps the value (stored as int8 as map_server does: 255 -> -1, 200 -> -56).
  EXPECT_EQ(as_ints(load_ros_map_image(meta)),
            (std::vector<int>{-1, -2, -51, 100, 60, -128, -56, -26, 0, 0, 0, 0}));
  meta.mode = RosMapMode::Trinary;
  meta.negate = true;
  // Negated, occ = v / 255: 255 -> 1, 254 -> 0.996, 205 -> 0.804 (100); 100 -> 0.392,
  // 60 -> 0.235, 128 -> 0.502 (-1); 200 -> 0.784, 230 -> 0.902 (100); 0 -> 0 (free).
  EXPECT_EQ(as_ints(load_ros_map_image(meta)),
            (std::vector<int>{100, 100, 100, -1, -1, -1, 100, 100, 0, 0, 0, 0}));
}

TEST(RosMap, AlphaIsNotAColourAndScaleMarksTransparentUnknown) {
  TempDir dir;
  // One row: opaque mid-grey, transparent mid-grey (BGRA).
  cv::Mat img(1, 2, CV_8UC4);
  img.at<cv::Vec4b>(0, 0) = {128, 128, 128, 255};
  img.at<cv::Vec4b>(0, 1) = {128, 128, 128, 0};
  ASSERT_TRUE(cv::imwrite((dir / "a.png").string(), img));
  RosMapMetadata meta;
  meta.image = dir / "a.png";
  meta.mode = RosMapMode::Scale;
  EXPECT_EQ(as_ints(load_ros_map_image(meta)), (std::vector<int>{66, -1}));
}

TEST(RosMap, WriteThenReadRoundTripsEveryCell) {
  TempDir dir;
  const core::GridGeometry g(5, 7, 0.05, {-1.25, 3.5});
  artifacts::OccupancyGrid grid(g, artifacts::Cell::Free);
  grid.set({0, 0}, artifacts::Cell::Occupied);
  grid.set({4, 6}, artifacts::Cell::Unknown);
  grid.set({2, 3}, artifacts::Cell::Occupied);
  grid.set({1, 5}, artifacts::Cell::Unknown);
  for (const char* ext : {".pgm", ".png"}) {
    const auto image = dir / (std::string("m") + ext);
    const auto yaml = dir / (std::string("m") + ext + ".yaml");
    write_ros_map(grid, image, yaml);
    const RosMap back = load_ros_map(yaml);
    EXPECT_EQ(back.width, 7);
    EXPECT_EQ(back.height, 5);
    EXPECT_EQ(back.at(0, 0), 100);
    EXPECT_EQ(back.at(4, 6), -1);
    EXPECT_EQ(back.at(0, 1), 0);
    EXPECT_EQ(to_occupancy_grid(back), grid) << ext;
  }
  // map_saver's bytes: P5 header, bottom grid row last.
  const std::string pgm = core::read_file(dir / "m.pgm");
  EXPECT_EQ(pgm.rfind("P5\n", 0), 0u);
  EXPECT_EQ(std::uint8_t(pgm[pgm.size() - 7]), 0);  // cell (0, 0): image bottom-left, occupied
  EXPECT_EQ(std::uint8_t(pgm[pgm.size() - 6]), 254);
}

TEST(RosMap, YawIsRefusedUnlessIgnored) {
  RosMap m = load_ros_map(kTestdata / "tiny.yaml");
  m.meta.origin_yaw_rad = 0.5;
  EXPECT_THROW(to_occupancy_grid(m), core::Error);
  const artifacts::OccupancyGrid g = to_occupancy_grid(m, true);
  EXPECT_EQ(g.geometry().origin_m(), (core::Vec2{1.5, -2.0}));
  EXPECT_EQ(g.at({1, 0}), artifacts::Cell::Occupied);
  EXPECT_EQ(g.at({1, 1}), artifacts::Cell::Unknown);
  EXPECT_EQ(g.at({0, 0}), artifacts::Cell::Free);
}

TEST(RosMap, BadYamlNamesFileLineAndKey) {
  TempDir dir;
  ASSERT_TRUE(cv::imwrite((dir / "m.pgm").string(), cv::Mat(2, 2, CV_8UC1, cv::Scalar(255))));
  const std::string good =
      "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
      "free_thresh: 0.196\n";
  write_text(dir / "good.yaml", good);
  EXPECT_NO_THROW(load_ros_map(dir / "good.yaml"));
  auto expect_error = [&](const std::string& text, const std::string& needle) {
    write_text(dir / "bad.yaml", text);
    try {
      load_ros_map(dir / "bad.yaml");
      ADD_FAILURE() << "no error for: " << text;
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
    }
  };
  expect_error(good + "colour: red\n", "unknown key 'colour'");
  expect_error(good + "mode: fancy\n", "mode 'fancy'");
  expect_error(
      "image: m.pgm\nresolution: fast\norigin: [0, 0, 0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
      "bad.yaml:2: resolution");
  expect_error(
      "image: m.pgm\nresolution: .nan\norigin: [0, 0, 0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
      "resolution");
  expect_error(
      "image: m.pgm\nresolution: 0.05\norigin: [0, 0]\nnegate: 0\n"
      "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
      "origin");
  expect_error(
      "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
      "occupied_thresh: 0.1\nfree_thresh: 0.6\n",
      "free_thresh");
  expect_error("image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n",
               "missing required key");
  expect_error("[1, 2", "bad.yaml");
}

TEST(RosMap, TheImageGivenForItsYamlIsRecognised) {
  TempDir dir;
  write_text(dir / "map.pgm", std::string("P5\n2 1\n255\n\x00\xfe", 13));
  try {
    read_ros_map_yaml(dir / "map.pgm");
    FAIL() << "an image was read as YAML";
  } catch (const core::Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("not a map_server YAML"), std::string::npos) << m;
    EXPECT_NE(m.find("image: map.pgm"), std::string::npos) << m;
  }
}

TEST(RosMap, ImplausibleResolutionAndOriginAreRefused) {
  TempDir dir;
  ASSERT_TRUE(cv::imwrite((dir / "m.pgm").string(), cv::Mat(2, 2, CV_8UC1, cv::Scalar(255))));
  auto error_of = [&](const std::string& resolution, const std::string& origin) {
    write_text(dir / "m.yaml", "image: m.pgm\nresolution: " + resolution + "\norigin: [" + origin +
                                   ", 0, 0]\nnegate: 0\noccupied_thresh: 0.65\n"
                                   "free_thresh: 0.196\n");
    try {
      load_ros_map(dir / "m.yaml");
    } catch (const core::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  // 1e-40 m and 1e-300 m cells made the ray tables hang downstream; 1e307 overflowed the extent.
  for (const char* r : {"1e-40", "1e-300", "1e307", "0", "-0.05"})
    EXPECT_NE(error_of(r, "0").find("resolution"), std::string::npos) << r;
  EXPECT_NE(error_of("50", "0").find("was it given in millimetres? 50 mm = 0.05 m"),
            std::string::npos);
  EXPECT_NE(error_of("0.05", "1e20").find("origin x: 1e+20 m is outside"), std::string::npos);
  EXPECT_EQ(error_of("0.05", "-12.5"), "");
}

TEST(RosMap, CorruptAndHugeImagesAreRefused) {
  TempDir dir;
  write_text(dir / "m.pgm", "P5\n4 4\n255\n\x01\x02");  // 16 pixels declared, 2 present
  RosMapMetadata meta;
  meta.image = dir / "m.pgm";
  EXPECT_THROW(load_ros_map_image(meta), core::Error);
  write_text(dir / "m.pgm", "P5\n100000 100000\n255\n");
  EXPECT_THROW(load_ros_map_image(meta), core::Error);
  meta.image = dir / "missing.pgm";
  EXPECT_THROW(load_ros_map_image(meta), core::Error);
}

// map_server's own test maps and the values its tests expect
// (datasets/maps/ros_map_server/expected_values.json, transcribed from map_server/test).
std::filesystem::path dataset_file(const std::filesystem::path& dir, const std::string& name) {
  if (std::filesystem::exists(dir / name)) return dir / name;
  const std::string prefix = "ros_map_server_";
  if (name.rfind(prefix, 0) == 0) return dir / name.substr(prefix.size());
  return dir / name;
}

std::vector<int> expected_data(const YAML::Node& n) {
  std::vector<int> v;
  for (const auto& x : n["data"]) v.push_back(x.as<int>());
  return v;
}

RosMapMetadata from_load_args(const std::filesystem::path& image, const YAML::Node& args) {
  RosMapMetadata meta;
  meta.image = image;
  meta.resolution_m = args["resolution"].as<double>();
  meta.negate = args["negate"].as<int>() != 0;
  meta.occupied_thresh = args["occupied_thresh"].as<double>();
  meta.free_thresh = args["free_thresh"].as<double>();
  return meta;
}

TEST(RosMapDataset, ReproducesMapServerExpectedValues) {
  FLOORCAST_DATASET_OR_SKIP(dir, "maps/ros_map_server");
  // JSON is YAML 1.2; yaml-cpp reads it.
  const YAML::Node expected = YAML::LoadFile((dir / "expected_values.json").string());

  const YAML::Node t1 = expected["testmap"];
  for (const char* key : {"image", "also"}) {
    const auto image = dataset_file(dir, t1[key].as<std::string>());
    const RosMap m = load_ros_map_image(from_load_args(image, t1["load_args"]));
    EXPECT_EQ(m.width, t1["width"].as<int>());
    EXPECT_EQ(m.height, t1["height"].as<int>());
    EXPECT_EQ(as_ints(m), expected_data(t1)) << image;
  }

  const YAML::Node t2 = expected["testmap2"];
  const RosMap m2 = load_ros_map(dataset_file(dir, t2["yaml"].as<std::string>()));
  const YAML::Node yv = t2["yaml_values"];
  EXPECT_DOUBLE_EQ(m2.meta.resolution_m, yv["resolution"].as<double>());
  EXPECT_DOUBLE_EQ(m2.meta.origin_x_m, yv["origin"][0].as<double>());
  EXPECT_DOUBLE_EQ(m2.meta.origin_y_m, yv["origin"][1].as<double>());
  EXPECT_DOUBLE_EQ(m2.meta.origin_yaw_rad, yv["origin"][2].as<double>());
  EXPECT_EQ(m2.meta.negate, yv["negate"].as<int>() != 0);
  EXPECT_DOUBLE_EQ(m2.meta.occupied_thresh, yv["occupied_thresh"].as<double>());
  EXPECT_DOUBLE_EQ(m2.meta.free_thresh, yv["free_thresh"].as<double>());
  EXPECT_EQ(m2.width, t2["width"].as<int>());
  EXPECT_EQ(m2.height, t2["height"].as<int>());
  EXPECT_EQ(as_ints(m2), expected_data(t2));

  const YAML::Node sp = expected["spectrum"];
  RosMapMetadata meta =
      from_load_args(dataset_file(dir, sp["image"].as<std::string>()), sp["load_args"]);
  const YAML::Node counts = sp["expected_counts"];
  std::map<int, int> hist;
  for (int v : as_ints(load_ros_map_image(meta))) ++hist[v];
  EXPECT_EQ(hist[100], counts["trinary"]["100"].as<int>());
  EXPECT_EQ(hist[0], counts["trinary"]["0"].as<int>());
  EXPECT_EQ(hist[-1], counts["trinary"]["-1 (255 as uint8)"].as<int>());
  meta.mode = RosMapMode::Scale;
  hist.clear();
  for (int v : as_ints(load_ros_map_image(meta))) ++hist[v];
  int middle = 0;
  for (int v = 1; v <= 99; ++v) middle += hist[v];
  EXPECT_EQ(hist[100], counts["scale"]["100"].as<int>());
  EXPECT_EQ(hist[0], counts["scale"]["0"].as<int>());
  EXPECT_EQ(middle, counts["scale"]["1..99 total"].as<int>());
  meta.mode = RosMapMode::Raw;
  hist.clear();
  for (int v : as_ints(load_ros_map_image(meta))) ++hist[std::uint8_t(v)];
  EXPECT_EQ(hist.size(), 256u);
  for (const auto& [value, n] : hist) EXPECT_EQ(n, 1) << "raw value " << value;
}

}  // namespace
}  // namespace floorcast::rosmap
