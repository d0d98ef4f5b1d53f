#include "floorcast/robot/state_file.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "floorcast/core/atomic_file.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/parse.hpp"

namespace floorcast::robot {

std::size_t format_state(const RobotState& s, char* buffer, std::size_t size) {
  const Eigen::Matrix3d& c = s.covariance;
  const int n = std::snprintf(buffer, size,
                              "floorcast-state 1\nmodule=%d\nx=%.6f\ny=%.6f\ntheta=%.8f\n"
                              "covariance=%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\nt=%.6f\n",
                              s.module, s.pose.x, s.pose.y, s.pose.theta, c(0, 0), c(0, 1), c(0, 2),
                              c(1, 0), c(1, 1), c(1, 2), c(2, 0), c(2, 1), c(2, 2), s.t_s);
  return n > 0 && std::size_t(n) < size ? std::size_t(n) : 0;
}

void write_state_file(const std::filesystem::path& path, const RobotState& s) {
  char buffer[512];
  const std::size_t n = format_state(s, buffer, sizeof buffer);
  if (n == 0) core::fail(path.string(), ": the state does not fit its buffer");
  core::write_file_atomically(path, std::string_view(buffer, n));
}

RobotState read_state_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) core::fail(path.string(), ": cannot read the state file (--resume needs one)");
  const std::string name = path.string();
  std::string line;
  if (!std::getline(in, line) || line != "floorcast-state 1")
    core::fail(name, ":1: expected the header 'floorcast-state 1'");
  RobotState s;
  bool have_module = false, have_x = false, have_y = false, have_theta = false, have_cov = false,
       have_t = false;
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      core::fail(name, ":", number, ": expected key=value, got '", line, "'");
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    const std::string what = name + ":" + std::to_string(number) + ": " + key;
    if (key == "covariance") {
      const auto v = core::parse_number_list(value, what, 9, 9);
      for (int i = 0; i < 9; ++i) s.covariance(i / 3, i % 3) = v[std::size_t(i)];
      have_cov = true;
      continue;
    }
    const double v = core::parse_number_list(value, what, 1, 1)[0];
    if (key == "module") {
      if (v != std::floor(v) || v < 0) core::fail(what, ": '", value, "' is not a module id");
      s.module = int(v);
      have_module = true;
    } else if (key == "x") {
      s.pose.x = v;
      have_x = true;
    } else if (key == "y") {
      s.pose.y = v;
      have_y = true;
    } else if (key == "theta") {
      s.pose.theta = v;
      have_theta = true;
    } else if (key == "t") {
      s.t_s = v;
      have_t = true;
    } else {
      core::fail(what, ": unknown key (expected module, x, y, theta, covariance, t)");
    }
  }
  const char* missing = !have_module  ? "module"
                        : !have_x     ? "x"
                        : !have_y     ? "y"
                        : !have_theta ? "theta"
                        : !have_cov   ? "covariance"
                        : !have_t     ? "t"
                                      : nullptr;
  if (missing) core::fail(name, ": the state has no '", missing, "'");
  if (!s.covariance.allFinite() || (s.covariance - s.covariance.transpose()).cwiseAbs().maxCoeff() >
                                       1e-9 * (1 + s.covariance.cwiseAbs().maxCoeff()))
    core::fail(name, ": the covariance is not finite and symmetric");
  return s;
}

}  // namespace floorcast::robot
