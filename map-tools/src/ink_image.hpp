#pragma once
// Internal: the pixel work behind floorcast/maptools/ink.hpp, on OpenCV images (BGR 8-bit).
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "floorcast/maptools/ink.hpp"
#include "floorcast/rosmap/image_decode.hpp"

namespace floorcast::maptools::ink {

// The print as 8-bit BGR over white paper (gray expanded, alpha composited over white, 16 bit
// scaled). An 8-bit BGR print is a view of the decoder's buffer, which `source` keeps alive (a
// 9600 x 6784 print is 195 MB: no copy). Errors name `name`.
struct ColourPrint {
  cv::Mat mat;
  rosmap::DecodedImage source;
};
ColourPrint decode_colour(const std::string& bytes, const std::string& name);
ColourPrint read_colour(const std::filesystem::path& path);

// The inks of a colour print: its colour histogram (5 bits a channel) walked from the most
// frequent bin, each bin either a shade of an ink found (on its paper-ink segment, within
// `tolerance`), a darker end of one (it replaces it), or a new ink; inks under 0.2 % of the
// non-paper pixels are mixtures where strokes of two colours meet, and are dropped.
// `step` > 1 samples every step-th pixel of every step-th row (enough to know the palette).
std::vector<InkColour> cluster_inks(const cv::Mat& bgr, double tolerance, int step = 1);

// Per pixel: 1 + the index of the nearest ink's segment within `tolerance` whose coverage is at
// least `min_coverage`, else 0 (CV_8UC1; at most 254 inks).
cv::Mat label_inks(const cv::Mat& bgr, const std::vector<InkColour>& inks, double tolerance,
                   double min_coverage);

// The darkness (255 * coverage) of the pixels nearest to one of `selected` among `palette`
// (selected included) within `tolerance`; 0 elsewhere. CV_8UC1, ready for threshold_ink.
cv::Mat ink_darkness(const cv::Mat& bgr, const std::vector<InkColour>& selected,
                     const std::vector<InkColour>& palette, double tolerance);

// The measures and guess of one ink's mask (255 = its pixels), lengths scaled by pixel_size_m.
// Without `shapes`, only the runs are measured (no component labelling, the costly part on a
// large print): the walls guess and wall_score are the same, the other guesses are not made
// (dimensions or unknown).
InkLayer describe_layer(const cv::Mat& mask, double pixel_size_m, bool shapes = true);

// The whole analysis of a colour print (analyse_print_layers without the file); with
// `labels`, the label image whose label k + 1 is layers[k]; `shapes` as describe_layer's.
PrintLayers analyse(const cv::Mat& bgr, double pixel_size_m, double tolerance, cv::Mat* labels,
                    bool shapes = true);

// Step 1 of build_plan_grid for a selection: the print's darkness counting only the selected
// inks (or the wall guess); `chosen` receives the colours used.
cv::Mat print_darkness(const std::filesystem::path& image, const InkSelection& selection,
                       double pixel_size_m, std::vector<InkColour>& chosen);

}  // namespace floorcast::maptools::ink
