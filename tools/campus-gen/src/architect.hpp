#pragma once
// The "architect's print" of a module (issue 15): what a user is handed instead of the clean wall
// print. Every layer in its own colour, anti-aliased over white paper: walls (exactly the clean
// print's strokes, so the wall colour alone gives the clean print's grid), door leaves with their
// swing arcs, furniture (desks, chairs, round tables), room labels, and dimension lines in the
// margin. map-tools' `--ink` and `layers` are tested against it.
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "campus.hpp"
#include "exports.hpp"

namespace floorcast::campus {

struct InkRgb {
  std::uint8_t r = 0, g = 0, b = 0;
  std::string hex() const;  // "#rrggbb"
};

// The layers in drawing order (walls last, on top: where a door's hinge meets a wall's end, the
// wall's pixels stay wall-coloured, as in the clean print).
enum class ArchLayer { Dimensions, Text, Furniture, Doors, Walls };
inline constexpr int kArchLayers = 5;
const char* layer_name(ArchLayer l);

struct ArchPalette {
  std::array<InkRgb, kArchLayers> ink;  // indexed by ArchLayer
  const InkRgb& operator[](ArchLayer l) const { return ink[std::size_t(l)]; }
};
// The module's palette: the wall colour varies by module (near-black, blue, brown) so that the
// tests see more than one; the others are fixed.
ArchPalette arch_palette(const ModuleDesign& m);

// The colour print (8-bit BGR, the clean print's size and margins). `clean` is the module's clean
// print (render_print), whose darkness becomes the wall layer's coverage; `rng` places the
// furniture and labels. With `doors_in_wall_colour`, the door leaves and swing arcs are drawn in
// the wall colour (as many offices print them: the door layer shares the walls' pen), the test
// material of `map-tools grid --open-doors`; everything else is as without it.
cv::Mat render_architect_print(const ModuleDesign& m, const RectilinearPlan& plan,
                               const cv::Mat& clean, Rng& rng, bool doors_in_wall_colour = false);

}  // namespace floorcast::campus
