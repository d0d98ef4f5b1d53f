#pragma once
// Coloured multi-layer prints (issue 15): an architect's print shows every CAD layer in its own
// colour, anti-aliased over white paper. A pixel mixing ink k with paper lies on the RGB segment
// paper-k (alpha compositing: c = (1 - a) white + a k), so it is assigned to the ink whose segment
// is nearest and its coverage a is its position along it. The inks themselves are found by
// clustering the print's colours back to the ends of those segments; each ink's strokes are then
// described (long straight double lines, arcs, small closed shapes, text-sized blobs) to guess
// which layer it is. Conventions: docs/map-preparation.md.
#include <filesystem>
#include <string>
#include <vector>

#include "floorcast/core/ink_colour.hpp"

namespace floorcast::maptools {

using core::InkColour;

// Which inks are obstacles in `grid`: none given = every non-white colour by its darkness (the
// clean-print rule); a list = only those; automatic = the ink guessed to be the walls.
struct InkSelection {
  std::vector<InkColour> colours;
  bool automatic = false;
  double tolerance = 48;  // RGB distance (0..441) of a pixel from an ink's paper-ink segment
  bool active() const { return automatic || !colours.empty(); }
  void validate() const;  // throws naming --ink-tolerance
};

enum class LayerGuess { Walls, Dimensions, Doors, Furniture, Text, Unknown };
const char* to_string(LayerGuess g);

// One ink of a print, with the measures its guess rests on (fractions of its ink pixels).
struct InkLayer {
  InkColour colour;
  long pixels = 0;       // pixels assigned to it with coverage >= 0.35
  double share = 0;      // of all ink pixels of the print
  double long_runs = 0;  // in horizontal or vertical runs >= 1 m
  double paired = 0;     // of those, with a parallel run 3..60 cm away (double lines)
  double small = 0;      // in components smaller than 30 cm (characters)
  double open_mid = 0;   // in open components of 0.5..2.6 m (door leaves with arcs)
  double closed = 0;     // in components enclosing a hole, under 3 m (furniture)
  LayerGuess guess = LayerGuess::Unknown;
  double wall_score = 0;       // long_runs * paired: the `--ink auto` choice is the largest
  std::string reason() const;  // the measures behind the guess, for the user
};

struct PrintLayers {
  int width = 0, height = 0;     // pixels
  long ink_pixels = 0;           // pixels assigned to some ink
  std::vector<InkLayer> layers;  // by decreasing share
  // The `--ink auto` choice: the best wall layer; throws naming `name` and listing the layers
  // when none looks like walls.
  const InkLayer& walls(const std::string& name) const;
};

// Finds and describes the inks of a print (PNG/BMP/PGM; a gray print has one ink, black).
// pixel_size_m scales the guess's lengths. With `contact_sheet`, also renders the PNG bytes of
// one panel per ink (the print first) into *contact_sheet.
PrintLayers analyse_print_layers(const std::filesystem::path& image, double pixel_size_m,
                                 double tolerance, std::string* contact_sheet = nullptr);

}  // namespace floorcast::maptools
