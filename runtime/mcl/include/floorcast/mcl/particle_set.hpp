#pragma once
// The particles as structure-of-arrays (x, y, heading, weight: the layout the per-particle
// loops stream through), sized once for a capacity. PoseArrays is the read-only slice the
// sensor models weigh, so that one pose (a test's, or a single hypothesis) goes through the
// same loop as the whole cloud.
#include <cstddef>
#include <span>
#include <vector>

#include "floorcast/core/error.hpp"
#include "floorcast/core/pose.hpp"

namespace floorcast::mcl {

struct PoseArrays {
  std::span<const double> x, y, theta;  // metres, metres, radians; equal sizes
  std::size_t size() const { return x.size(); }
};

class ParticleSet {
 public:
  explicit ParticleSet(int capacity)
      : x_(std::size_t(capacity)),
        y_(std::size_t(capacity)),
        theta_(std::size_t(capacity)),
        weight_(std::size_t(capacity)) {}

  int capacity() const { return int(x_.size()); }
  int size() const { return n_; }
  // Sets the count; the contents of new slots are unspecified until written.
  void resize(int n) {
    if (n < 0 || n > capacity()) core::fail("mcl: ", n, " particles; the capacity is ", capacity());
    n_ = n;
  }

  core::Pose2 pose(int i) const {
    return {x_[std::size_t(i)], y_[std::size_t(i)], theta_[std::size_t(i)]};
  }
  void set_pose(int i, const core::Pose2& p) {
    x_[std::size_t(i)] = p.x;
    y_[std::size_t(i)] = p.y;
    theta_[std::size_t(i)] = p.theta;
  }
  double x(int i) const { return x_[std::size_t(i)]; }
  double y(int i) const { return y_[std::size_t(i)]; }
  double theta(int i) const { return theta_[std::size_t(i)]; }
  double weight(int i) const { return weight_[std::size_t(i)]; }
  double& weight(int i) { return weight_[std::size_t(i)]; }

  std::span<const double> weights() const { return {weight_.data(), std::size_t(n_)}; }
  std::span<double> weights() { return {weight_.data(), std::size_t(n_)}; }
  PoseArrays poses() const {
    const auto n = std::size_t(n_);
    return {{x_.data(), n}, {y_.data(), n}, {theta_.data(), n}};
  }
  // Exchanges the poses (not the weights) with `other`: the resampler builds the new cloud in
  // a second set and swaps it in without copying.
  void swap_poses(ParticleSet& other) {
    x_.swap(other.x_);
    y_.swap(other.y_);
    theta_.swap(other.theta_);
  }

 private:
  std::vector<double> x_, y_, theta_, weight_;
  int n_ = 0;
};

}  // namespace floorcast::mcl
