#pragma once
// The plausibility bounds of map-tools' own quantities (docs/reliability.md "Maps and polygons").
// Lengths, cell sizes and coordinates shared with the other tools are floorcast/core/limits.hpp's;
// these are the ones only map preparation has. Each bound says why it is where it is.
#include <cstddef>

#include "floorcast/core/limits.hpp"

namespace floorcast::maptools::bounds {

// DXF bulge = tan(theta / 4): 1 is a semicircle, 2.414 a three-quarter circle, 100 an arc of
// 357.7 deg. CAD exports full circles as two semicircles; a larger bulge is a near-full circle
// on a tiny chord (1e6 on a 1 m chord: a 250 km radius), i.e. a corrupt or misread column.
inline constexpr core::Quantity kBulge{"bulge", "", -100.0, 100.0, true};
// Breaks in the drawing's polylines to close: CAD slop is millimetres to centimetres; closing
// more than 1 m would seal doorways (0.8-0.9 m), and the dilation and the grow step cost time in
// proportion to the radius.
inline constexpr core::Quantity kGapClose{"gap to close", "m", 1e-4, 1.0, true};
// Ink components smaller than this are specks: dust and text dots are millimetres; 1 m is
// already a pillar.
inline constexpr core::Quantity kSpeck{"speck size", "m", 1e-4, 1.0, true};
// Erosion radius: robot radius plus clearance. 0 (off) or 1 mm .. 10 m.
inline constexpr core::Quantity kErosion{"erosion radius", "m", 1e-3, 10.0, true};
// Ring fitting: the polygon's largest deviation from the curve, and the node spacing on arcs.
inline constexpr core::Quantity kTolerance{"tolerance", "m", 1e-4, 1.0, false};
inline constexpr core::Quantity kSpacing{"node spacing", "m", 1e-3, 100.0, false};
// Border of unknown cells around a log's scanned area.
inline constexpr core::Quantity kMargin{"margin", "m", 0.0, 100.0, true};

// Vertices of one polyline CSV after arcs are expanded (before fitting): 2 million (a 256 MB CSV
// holds about 10 million rows; fitting is O(n log n)).
inline constexpr std::size_t kMaxDenseVertices = 2'000'000;
// Vertices of all rings after fitting, what the exact Boolean and Minkowski stages get: their
// cost grows faster than linearly with the vertices that no simplification within the tolerance
// removes. At this size the worst case (a zigzag of 15 000 corners, BM_PolygonsZigzag) takes
// about 9 CPU-s and 0.4 GB.
inline constexpr std::size_t kMaxFittedVertices = 15'000;

// Entities of one DXF drawing, on every layer, blocks expanded (an INSERT of a block of 100
// entities counts 100): a floor plan holds 10^4 to 10^5 (text, hatching and dimensions
// included); reading 500 000 takes about a second and a few hundred MB. More is a whole
// site in one file, or a block array exploding.
inline constexpr std::size_t kMaxDxfEntities = 500'000;
// Blocks inserted in blocks: CAD libraries nest 3 or 4 deep; deeper is a cycle in disguise.
inline constexpr int kMaxDxfBlockDepth = 16;

}  // namespace floorcast::maptools::bounds
