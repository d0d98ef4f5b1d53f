#include "floorcast/rosmap/image_decode.hpp"

#include <gtest/gtest.h>

#include <cstring>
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

TEST(ImageDecode, PlainImageHoldsTheSamplesAsStored) {
  cv::Mat bgra(3, 5, CV_8UC4, cv::Scalar(10, 20, 30, 40));
  bgra.at<cv::Vec4b>(2, 4) = {1, 2, 3, 4};
  const DecodedImage a = decode_image_checked(encode(bgra, ".png"), "a.png");
  EXPECT_EQ(a.width(), 5);
  EXPECT_EQ(a.height(), 3);
  EXPECT_EQ(a.channels(), 4);
  EXPECT_EQ(a.bytes_per_sample(), 1);
  EXPECT_GE(a.row_bytes(), 20u);
  EXPECT_EQ(a.row(0)[2], 30);
  EXPECT_EQ(a.row(2)[4 * 4 + 3], 4);

  cv::Mat g16(2, 3, CV_16UC1, cv::Scalar(1000));
  g16.at<std::uint16_t>(1, 2) = 65000;
  const DecodedImage b = decode_image_checked(encode(g16, ".png"), "b.png");
  EXPECT_EQ(b.channels(), 1);
  EXPECT_EQ(b.bytes_per_sample(), 2);
  std::uint16_t v = 0;
  std::memcpy(&v, b.row(1) + 2 * 2, 2);
  EXPECT_EQ(v, 65000);

  const DecodedImage copy = b;  // shares the pixels
  EXPECT_EQ(copy.row(0), b.row(0));
}

TEST(ImageDecode, RefusesWhatIsNotAnImageNamingIt) {
  try {
    decode_image_checked("definitely not an image", "x.png");
    FAIL() << "no throw";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("x.png"), std::string::npos);
  }
  std::string png = encode(cv::Mat(40, 40, CV_8UC1, cv::Scalar(7)), ".png");
  png.resize(png.size() / 2);
  EXPECT_THROW(decode_image_checked(png, "half.png"), core::Error);
}

}  // namespace
}  // namespace floorcast::rosmap
