#include "floorcast/sim_world/outputs.hpp"

#include <algorithm>

#include "floorcast/core/error.hpp"
#include "floorcast/picture/picture.hpp"

namespace floorcast::sim_world {

namespace pic = floorcast::picture;

CsvLog::CsvLog(std::filesystem::path target, const std::string& header) : file_(std::move(target)) {
  out_.open(file_.temp_path(), std::ios::binary);
  if (!out_) core::fail("cannot write ", file_.temp_path().string());
  out_ << header << '\n';
}

void CsvLog::row(const std::string& line) { out_ << line << '\n'; }

void CsvLog::flush() { out_.flush(); }

void CsvLog::commit() {
  out_.flush();
  if (!out_) core::fail("writing ", file_.target().string(), " failed");
  out_.close();
  file_.commit();
}

void draw_truth(const ModuleMap& module, const std::vector<core::Vec2>& track,
                const std::vector<core::Vec2>& bumps, const std::filesystem::path& png) {
  const auto& g = module.geometry();
  // At least one pixel per cell, at most 2000 pixels on the longer side.
  const int scale = std::max(1, 2000 / std::max(g.rows(), g.cols()));
  const int w = std::min(16384, g.cols() * scale), h = std::min(16384, g.rows() * scale);
  pic::Canvas canvas(w, h);
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c) {
      const auto cell = module.grid().at({r, c});
      if (cell == artifacts::Cell::Free) continue;
      const pic::Rgb colour = cell == artifacts::Cell::Occupied ? pic::kBlack : pic::kLightGrey;
      const int x0 = c * scale, y0 = h - (r + 1) * scale;
      canvas.rect(x0, y0, x0 + scale - 1, y0 + scale - 1, colour);
    }
  pic::MapCanvas map(canvas, g.origin_m(), scale / g.resolution_m());
  for (const auto& d : module.doors()) map.line(d.a, d.b, pic::kBlue, 3);
  for (const auto& car : module.cars()) {
    for (const auto& s : car.walls()) map.line(s.a, s.b, pic::kRed, 2);
    map.line(car.a, car.b, pic::kRed, 1);
  }
  for (std::size_t i = 1; i < track.size(); ++i) map.line(track[i - 1], track[i], pic::kPurple, 2);
  for (const auto& b : bumps) map.disc(b, 5, pic::kOrange);
  if (!track.empty()) {
    map.disc(track.front(), 6, pic::kGreen);
    map.disc(track.back(), 6, pic::kRed);
  }
  pic::write_png(canvas, png);
}

}  // namespace floorcast::sim_world
