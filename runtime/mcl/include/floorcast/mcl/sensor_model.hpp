#pragma once
// The seam between the filter and a measurement model p(z | x) (Thrun et al. 2005, ch. 6): per
// scan, prepare() turns the selected beams into the model's lookups; weigh() scores poses.
// One hot loop per model: the filter weighs its cloud and a test its one pose through the same
// weigh() (log_likelihood() passes a one-pose span). Models own their per-beam scratch.
#include <span>

#include "floorcast/core/pose.hpp"
#include "floorcast/mcl/beam_model.hpp"
#include "floorcast/mcl/particle_set.hpp"

namespace floorcast::mcl {

// How much worse than the worst in-map reading a beam scores when the sensor sits outside the
// free space (inside a wall, off the map): e^-10 per beam, so such particles lose every
// resampling without making the weights non-finite.
inline constexpr double kOutsidePenaltyPerBeam = 10.0;

class SensorModel {
 public:
  virtual ~SensorModel() = default;
  // The beams of one scan (bearings in the robot frame). global: weigh with the global-
  // localization variant of the model where it has one (SensorConfig::global_sigma_hit_m).
  // Allocates nothing.
  virtual void prepare(const SelectedBeams& beams, bool global) = 0;
  // loglik[i] = log p(z | poses[i]) for the beams of the last prepare(), a sum over the beams
  // (0 with no beams). Returns how many poses had their sensor outside the free space (they
  // score the outside penalty). loglik.size() >= poses.size().
  virtual int weigh(const PoseArrays& poses, std::span<double> loglik) const = 0;

  // log p(z | pose) for one pose, by weigh() on a one-pose span.
  double log_likelihood(const core::Pose2& pose) const {
    const double x = pose.x, y = pose.y, t = pose.theta;
    double l = 0;
    weigh(PoseArrays{{&x, 1}, {&y, 1}, {&t, 1}}, {&l, 1});
    return l;
  }
};

}  // namespace floorcast::mcl
