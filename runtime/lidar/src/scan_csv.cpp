#include "floorcast/lidar/scan_csv.hpp"

#include <cstdio>
#include <numbers>

#include "floorcast/core/atomic_file.hpp"

namespace floorcast::lidar {

std::string scans_to_csv(const std::vector<io::Scan>& scans) {
  std::string out = "scan,angle_deg,range_m,quality\n";
  char line[96];
  for (std::size_t s = 0; s < scans.size(); ++s)
    for (std::size_t i = 0; i < scans[s].size(); ++i) {
      const int n = std::snprintf(line, sizeof line, "%zu,%.4f,%.4f,%u\n", s,
                                  double(scans[s].bearing_rad[i]) * 180.0 / std::numbers::pi,
                                  double(scans[s].range_m[i]), unsigned(scans[s].quality[i]));
      out.append(line, std::size_t(n));
    }
  return out;
}

void write_scans_csv(const std::filesystem::path& path, const std::vector<io::Scan>& scans) {
  core::write_file_atomically(path, scans_to_csv(scans));
}

}  // namespace floorcast::lidar
