#include "floorcast/picture/picture.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "floorcast/core/error.hpp"

namespace floorcast::picture {
namespace {

std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t i) {
  return std::uint32_t(b[i]) << 24 | std::uint32_t(b[i + 1]) << 16 | std::uint32_t(b[i + 2]) << 8 |
         b[i + 3];
}

// Decodes our own PNG independently of the encoder's code path: walks the chunks, checks every
// CRC, inflates IDAT and compares the pixels.
TEST(Png, ChunksCrcsAndPixelsDecode) {
  Canvas c(5, 3, kWhite);
  c.set(0, 0, kRed);
  c.set(4, 2, kBlue);
  const auto png = encode_png(c);
  ASSERT_GE(png.size(), 8u);
  EXPECT_EQ(png[0], 0x89);
  EXPECT_EQ(png[1], 'P');
  std::size_t i = 8;
  std::vector<std::uint8_t> idat;
  std::vector<std::string> types;
  while (i < png.size()) {
    const std::uint32_t len = be32(png, i);
    const std::string type(png.begin() + long(i + 4), png.begin() + long(i + 8));
    types.push_back(type);
    const uLong crc = crc32(0L, png.data() + i + 4, uInt(len + 4));
    EXPECT_EQ(be32(png, i + 8 + len), std::uint32_t(crc)) << type;
    if (type == "IHDR") {
      EXPECT_EQ(be32(png, i + 8), 5u);
      EXPECT_EQ(be32(png, i + 12), 3u);
    }
    if (type == "IDAT")
      idat.insert(idat.end(), png.begin() + long(i + 8), png.begin() + long(i + 8 + len));
    i += 12 + len;
  }
  EXPECT_EQ(types, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
  std::vector<std::uint8_t> raw(3 * (1 + 5 * 3));
  uLongf n = uLongf(raw.size());
  ASSERT_EQ(uncompress(raw.data(), &n, idat.data(), uLong(idat.size())), Z_OK);
  ASSERT_EQ(n, raw.size());
  EXPECT_EQ(raw[0], 0);                             // filter byte of row 0
  EXPECT_EQ(raw[1], kRed.r);                        // pixel (0, 0)
  EXPECT_EQ(raw[2 * 16 + 1 + 4 * 3 + 2], kBlue.b);  // pixel (4, 2)
}

TEST(Canvas, ClipsAndRefusesAbsurdSizes) {
  Canvas c(10, 10);
  c.line(-100, 5, 1e12, 5, kBlack);  // far outside: clipped, no long loop
  EXPECT_EQ(c.at(9, 5).r, 0);
  c.disc(5, 5, 1.0, kRed);
  EXPECT_EQ(c.at(5, 5).r, kRed.r);
  c.set(-1, 3, kRed);  // ignored
  EXPECT_THROW(Canvas(0, 10), core::Error);
  EXPECT_THROW(Canvas(100000, 10), core::Error);
  EXPECT_THROW(c.at(10, 0), core::Error);
}

TEST(MapCanvas, YUpInTheMapIsUpInThePicture) {
  Canvas c(100, 50);
  MapCanvas m(c, {0, 0}, 10.0);  // 10 px per metre: 10 m x 5 m
  EXPECT_DOUBLE_EQ(m.px(1.0), 10.0);
  EXPECT_DOUBLE_EQ(m.py(0.0), 50.0);
  EXPECT_DOUBLE_EQ(m.py(5.0), 0.0);
  EXPECT_DOUBLE_EQ(MapCanvas::fit_scale({20, 10}, 800), 40.0);
}

TEST(WritePng, AtomicAndOnlyUnderAPngName) {
  const auto dir = std::filesystem::temp_directory_path() / "floorcast_picture_test";
  std::filesystem::create_directories(dir);
  Canvas c(4, 4);
  write_png(c, dir / "a.png");
  std::ifstream in(dir / "a.png", std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(bytes.size(), encode_png(c).size());
  EXPECT_THROW(write_png(c, dir / "a.jpg"), core::Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "a.jpg"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace floorcast::picture
