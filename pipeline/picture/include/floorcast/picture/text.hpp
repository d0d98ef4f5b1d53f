#pragma once
// Labels on the plots (axis ticks, panel titles, legends): a 5 x 7 pixel bitmap font in the
// style of the classic HD44780 character-LCD glyphs, digits, the Latin capitals and the
// punctuation that numbers and units need. Lower-case letters are drawn as capitals. A glyph
// cell is 6 x 8 pixels (one column and one row of spacing) times `scale`.
#include <string_view>

#include "floorcast/picture/picture.hpp"

namespace floorcast::picture {

inline constexpr int kGlyphWidth = 5, kGlyphHeight = 7;
inline constexpr int kGlyphAdvance = kGlyphWidth + 1;

// True when `c` has a glyph (digits, letters of either case, space and . , - + : % ( ) / _ = < >).
bool has_glyph(char c);
// Width in pixels of `text` drawn at `scale` (no trailing spacing column).
int text_width(std::string_view text, int scale = 1);
inline int text_height(int scale = 1) { return kGlyphHeight * scale; }
// Draws `text` with its top-left corner at pixel (x, y); pixels outside the canvas are skipped.
// Throws floorcast::core::Error naming the character when one has no glyph, before drawing.
void draw_text(Canvas& canvas, int x, int y, std::string_view text, Rgb colour, int scale = 1);

}  // namespace floorcast::picture
