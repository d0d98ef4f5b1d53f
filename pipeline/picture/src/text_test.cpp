#include "floorcast/picture/text.hpp"

#include <gtest/gtest.h>

#include <string>

#include "floorcast/core/error.hpp"

namespace floorcast::picture {
namespace {

// The glyph as drawn, read back from the canvas one sample per font pixel: '#' ink, '.' not.
std::string read_back(const Canvas& c, int x0, int y0, int scale) {
  std::string s;
  for (int row = 0; row < kGlyphHeight; ++row)
    for (int col = 0; col < kGlyphWidth; ++col) {
      const Rgb p = c.at(x0 + col * scale, y0 + row * scale);
      s += p.r == kBlack.r && p.g == kBlack.g && p.b == kBlack.b ? '#' : '.';
    }
  return s;
}

int ink(const Canvas& c) {
  int n = 0;
  for (int y = 0; y < c.height(); ++y)
    for (int x = 0; x < c.width(); ++x) n += c.at(x, y).r == 0;
  return n;
}

TEST(Text, DrawsTheGlyphsPixelForPixelAtTheirPlace) {
  Canvas c(40, 20, kWhite);
  draw_text(c, 2, 3, "1L", kBlack);
  // The expectations are written out here, not taken from the font table.
  EXPECT_EQ(read_back(c, 2, 3, 1),
            "..#.."
            ".##.."
            "..#.."
            "..#.."
            "..#.."
            "..#.."
            ".###.");
  EXPECT_EQ(read_back(c, 2 + kGlyphAdvance, 3, 1),
            "#...."
            "#...."
            "#...."
            "#...."
            "#...."
            "#...."
            "#####");
  EXPECT_EQ(ink(c), 10 + 11);  // nothing drawn outside the two glyphs
  EXPECT_EQ(c.at(1, 3).r, 255);
}

TEST(Text, ScaleMultipliesEveryFontPixel) {
  Canvas c(30, 30, kWhite);
  draw_text(c, 0, 0, "-", kBlack, 3);
  // '-' is row 3, five pixels wide: a 15 x 3 bar at rows 9..11.
  EXPECT_EQ(ink(c), 15 * 3);
  EXPECT_EQ(c.at(0, 9).r, 0);
  EXPECT_EQ(c.at(14, 11).r, 0);
  EXPECT_EQ(c.at(15, 10).r, 255);
  EXPECT_EQ(c.at(7, 8).r, 255);
}

TEST(Text, LowerCaseIsDrawnAsCapitals) {
  Canvas a(20, 10, kWhite), b(20, 10, kWhite);
  draw_text(a, 1, 1, "ms", kBlack);
  draw_text(b, 1, 1, "MS", kBlack);
  EXPECT_EQ(a.rgb(), b.rgb());
  EXPECT_GT(ink(a), 0);
}

TEST(Text, WidthAndClipping) {
  EXPECT_EQ(text_width(""), 0);
  EXPECT_EQ(text_width("8"), 5);
  EXPECT_EQ(text_width("20 ms", 2), (5 * 6 - 1) * 2);
  Canvas c(8, 8, kWhite);
  EXPECT_NO_THROW(draw_text(c, -3, -3, "88", kBlack));  // partly outside: clipped, no throw
  EXPECT_GT(ink(c), 0);
}

TEST(Text, RefusesACharacterWithoutAGlyphBeforeDrawing) {
  Canvas c(40, 10, kWhite);
  try {
    draw_text(c, 0, 0, "12#", kBlack);
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'#'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(ink(c), 0);
  EXPECT_FALSE(has_glyph('#'));
  EXPECT_TRUE(has_glyph('q'));
  EXPECT_THROW(draw_text(c, 0, 0, "1", kBlack, 0), core::Error);
}

}  // namespace
}  // namespace floorcast::picture
