#include "floorcast/rosmap/image_header.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "floorcast/core/error.hpp"

namespace floorcast::rosmap {
namespace {

std::string encode(const cv::Mat& m, const std::string& ext) {
  std::vector<std::uint8_t> buf;
  EXPECT_TRUE(cv::imencode(ext, m, buf));
  return std::string(buf.begin(), buf.end());
}

TEST(ImageHeader, ReadsPngBmpPgmDimensions) {
  const cv::Mat gray(7, 11, CV_8UC1, cv::Scalar(3));
  const cv::Mat bgra(5, 9, CV_8UC4, cv::Scalar(1, 2, 3, 4));
  ImageHeader h = probe_image_header(encode(gray, ".png"), "a.png");
  EXPECT_EQ(h.format, ImageFormat::Png);
  EXPECT_EQ(h.width, 11);
  EXPECT_EQ(h.height, 7);
  EXPECT_EQ(h.channels, 1);
  h = probe_image_header(encode(bgra, ".png"), "b.png");
  EXPECT_EQ(h.channels, 4);
  h = probe_image_header(encode(gray, ".bmp"), "c.bmp");
  EXPECT_EQ(h.format, ImageFormat::Bmp);
  EXPECT_EQ(h.width, 11);
  EXPECT_EQ(h.height, 7);
  h = probe_image_header("P5\n# comment\n11 7\n255\n", "d.pgm");
  EXPECT_EQ(h.format, ImageFormat::Pnm);
  EXPECT_EQ(h.width, 11);
  EXPECT_EQ(h.height, 7);
  EXPECT_EQ(h.bit_depth, 8);
}

TEST(ImageHeader, RefusesHugeDeclaredSizeBeforeDecoding) {
  // A PNG whose IHDR declares 100000 x 100000 pixels and has no data at all.
  std::string png = encode(cv::Mat(1, 1, CV_8UC1, cv::Scalar(0)), ".png");
  auto put_be32 = [&](std::size_t at, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) png[at + std::size_t(k)] = char((v >> (24 - 8 * k)) & 0xff);
  };
  put_be32(16, 100000);
  put_be32(20, 100000);
  png.resize(40);
  try {
    probe_image_header(png, "huge.png");
    FAIL() << "expected an error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("huge.png"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("100000 x 100000"), std::string::npos);
  }
  EXPECT_THROW(probe_image_header("P5 100000 100000 255\n", "huge.pgm"), core::Error);
}

TEST(ImageHeader, RefusesZeroSizeTruncatedAndUnknown) {
  EXPECT_THROW(probe_image_header("P5 0 10 255\n", "zero.pgm"), core::Error);
  EXPECT_THROW(probe_image_header("\x89PNG\r\n\x1a\n\0\0", "short.png"), core::Error);
  EXPECT_THROW(probe_image_header("BM\x10", "short.bmp"), core::Error);
  EXPECT_THROW(probe_image_header("GIF89a....", "x.gif"), core::Error);
  EXPECT_THROW(probe_image_header("", "empty.png"), core::Error);
  EXPECT_THROW(probe_image_header("P5 10 x 255\n", "bad.pgm"), core::Error);
}

}  // namespace
}  // namespace floorcast::rosmap
