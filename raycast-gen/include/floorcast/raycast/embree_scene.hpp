#pragma once
// The Embree scene of a segment set (docs/raycast.md#embree). Embree is PRIVATE to this
// library: this header names none of its types.
//
// Each 2D segment becomes ONE vertical triangle whose cross-section at the rays' height z0 is
// the segment extended by eps at both ends (see embree_scene.cpp for the construction): one
// primitive per wall run, and no internal triangle edge at the rays' height that a
// non-watertight intersector could leak through. The eps overlap closes every joint (L corners,
// diagonal corner contacts) against float rounding. Embree answers in float; every hit is then
// settled in double against the original segment (ray_segment's formula), and a hit that lands
// on an extension (the ray grazes a segment end) is reported as unsettled so that the caller
// recasts that one ray with an exact caster.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "floorcast/casters/scene.hpp"
#include "floorcast/core/geometry.hpp"

namespace floorcast::raycast {

enum class BuildQuality { Low, Medium, High };

struct EmbreeTuning {
  bool robust = false;   // RTC_SCENE_FLAG_ROBUST
  bool compact = false;  // RTC_SCENE_FLAG_COMPACT
  BuildQuality quality = BuildQuality::High;
  bool coherent = true;       // RTC_INTERSECT_CONTEXT_FLAG_COHERENT
  std::string device_config;  // rtcNewDevice's string, e.g. "isa=avx2"
};

// Lane result that could not be settled exactly (grazing a segment end).
inline constexpr double kUnsettled = -1.0;

class EmbreeScene {
 public:
  // extent: the box the rays live in (the grid); coordinates are taken relative to its centre
  // so float keeps the most precision.
  EmbreeScene(std::vector<casters::Segment> segments, const core::GridGeometry& extent,
              const EmbreeTuning& tuning);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  std::size_t segment_count() const;
  double extension_m() const;

  // Up to 16 rays with one common unit direction from origins[0..n) (rtcIntersect16): out[i] is
  // the exact range capped at max_range_m, or kUnsettled. tnear (optional) gives each ray a
  // distance it certainly travels before any hit (a clearance): Embree then skips the BVH nodes
  // the ray leaves before it.
  void cast_same_direction16(const core::Vec2* origins, int n, core::Vec2 dir, double max_range_m,
                             double* out, const float* tnear = nullptr) const;
  // The same for every direction of dirs[0..count): out[k * 16 + i] for ray i, direction k.
  // One packet set up once for all directions (what the table builder calls per tile).
  void cast_tile16(const core::Vec2* origins, int n, const core::Vec2* dirs, int count,
                   double max_range_m, double* out) const;
  // Up to 16 rays from one origin with directions dirs[0..n) (rtcIntersect16).
  void cast_same_origin16(core::Vec2 origin, const core::Vec2* dirs, int n, double max_range_m,
                          double* out) const;
  // n rays as one stream (rtcIntersect1M); n <= kStreamMax.
  static constexpr int kStreamMax = 256;
  void cast_stream(const core::Vec2* origins, const core::Vec2* dirs, int n, double max_range_m,
                   double* out) const;
  // One ray (rtcIntersect1).
  double cast1(core::Vec2 origin, core::Vec2 dir, double max_range_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace floorcast::raycast
