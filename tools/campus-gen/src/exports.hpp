#pragma once
// What the generator writes: the "CAD exports" of each module (print PNG, polyline CSVs), the
// building manifest, the runtime's sounds and an overview picture.
#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "campus.hpp"

namespace floorcast::campus {

// Deterministic draws: mt19937_64's sequence is fixed by the standard, and so is this mapping
// (std::uniform_*_distribution is not: it differs between standard libraries).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double uniform() { return double(g_() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  int below(int n) { return int(uniform() * n); }

 private:
  std::mt19937_64 g_;
};

// The module's traced plan (union of its wall rectangles in the geometry frame).
RectilinearPlan plan_of(const ModuleDesign& m);
// Checks the design: one connected free region, no touching boundaries, curved obstacles and
// seeds clear of the walls, portals on free space. Throws naming the module and the problem.
void validate(const ModuleDesign& m, const RectilinearPlan& plan);

struct PrintStyle {
  double corner_gap_probability = 0.1;           // of a stroke stopping 2..4 px short of a corner
  int stray_marks_min = 3, stray_marks_max = 6;  // specks and scratches (< 3 px) inside rooms
};
// The CAD print at 1 px = 1 cm, 8-bit gray, white paper, walls as anti-aliased 2 px strokes.
cv::Mat render_print(const ModuleDesign& m, const RectilinearPlan& plan, Rng& rng,
                     const PrintStyle& style = {});
// Size in pixels of the drawing itself (the print without its margins).
cv::Size drawing_size(const ModuleDesign& m);

// The obstacles as closed rings (walls, pillars, shelves, curved pieces), in the module's form.
std::string walls_csv(const ModuleDesign& m);
std::string boundary_csv(const ModuleDesign& m);
std::string building_yaml(const CampusDesign& c);

// A 16-bit mono PCM WAV of a sequence of bell-like notes (frequency Hz, start s, length s).
struct Note {
  double hz, start_s, length_s;
};
std::string wav_notes(const std::vector<Note>& notes, int sample_rate = 22050);
// name -> notes of the runtime's cues (progress-25/50/75/100, lost).
std::vector<std::pair<std::string, std::vector<Note>>> sound_cues();

// Writes building.yaml and modules/NN/{plan.png, walls.csv, boundary.csv, plan.dxf} under `out`
// (plan.dxf: dxf_export.hpp), and with `architect_prints` also modules/NN/architect.png
// (architect.hpp), and with `wall_colour_doors` also modules/NN/architect-doors.png, the same
// print with the doors drawn in the wall colour.
void write_campus(const CampusDesign& c, const std::filesystem::path& out, std::uint64_t seed,
                  bool architect_prints = false, bool wall_colour_doors = false);
// An 8-bit image as PNG, written atomically.
void write_png(const std::filesystem::path& path, const cv::Mat& img);
void write_sounds(const std::filesystem::path& dir);
// A colour picture of every floor, 10 px per metre, with module ids, doors and lifts.
void write_overview(const CampusDesign& c, const std::filesystem::path& png);

}  // namespace floorcast::campus
