#include "floorcast/robot/scan_motion.hpp"

#include <cmath>

namespace floorcast::robot {

void compensate_motion(io::Scan& scan, const core::Pose2& start_in_end, const core::Pose2& mount) {
  const std::size_t n = scan.size();
  if (n < 2) return;
  if (start_in_end.x == 0 && start_in_end.y == 0 && start_in_end.theta == 0) return;
  scan.uniform.reset();
  const core::Pose2 unmount = mount.inverse();
  const double last = double(n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double g = 1.0 - double(i) / last;  // 1 at the first node, 0 at the last
    const core::Pose2 at{g * start_in_end.x, g * start_in_end.y, g * start_in_end.theta};
    // The LIDAR's pose at this node, in the LIDAR frame at the revolution's end.
    const core::Pose2 lidar = unmount.compose(at).compose(mount);
    const double b = double(scan.bearing_rad[i]);
    const double r = double(scan.range_m[i]);
    if (!(r > 0) || !std::isfinite(r)) {  // no return: only its direction moves
      scan.bearing_rad[i] = float(core::wrap_angle(b + lidar.theta));
      continue;
    }
    const double c = std::cos(lidar.theta), s = std::sin(lidar.theta);
    const double ex = r * std::cos(b), ey = r * std::sin(b);
    const double x = lidar.x + c * ex - s * ey, y = lidar.y + s * ex + c * ey;
    scan.bearing_rad[i] = float(std::atan2(y, x));
    scan.range_m[i] = float(std::hypot(x, y));
  }
}

}  // namespace floorcast::robot
