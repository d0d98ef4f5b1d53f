#pragma once
// `floorcast replay --png`: a replay drawn over its map. The map is the table's cast mask (free
// space white, the rest grey, walls black where grey meets white); the reference track green
// when the log has one, the estimate blue (light blue before a global run converged), the
// particle snapshots orange, the convergence point red, the start a black pose marker.
#include <vector>

#include "floorcast/artifacts/ray_table_view.hpp"
#include "floorcast/logs/track.hpp"
#include "floorcast/picture/picture.hpp"
#include "floorcast/replay/replay.hpp"

namespace floorcast::replay {

inline constexpr picture::Rgb kEstimateColour = picture::kBlue, kEarlyEstimateColour{150, 180, 240},
                              kReferenceColour = picture::kGreen,
                              kParticleColour = picture::kOrange,
                              kConvergenceColour = picture::kRed,
                              kUnknownColour = picture::kLightGrey, kWallColour = picture::kBlack;

// The picture, the map's longer side at most `max_side` pixels (a 300 m map at 5 cm is drawn
// from one cast-mask byte per pixel, not from all 36 million cells). `reference` may be empty.
picture::Canvas draw_replay(const artifacts::RayTableView& table, const ReplayResult& result,
                            const std::vector<logs::TrackRow>& reference, int max_side = 1600);

}  // namespace floorcast::replay
