#include "floorcast/maptools/rings.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>

#include "floorcast/core/error.hpp"

namespace floorcast::maptools {
namespace {

double distance_to_ring(core::Vec2 p, const artifacts::Ring& r) {
  double best = 1e300;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const core::Vec2 a = r[i], b = r[(i + 1) % r.size()];
    const core::Vec2 ab = b - a;
    const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
    best = std::min(best, norm(p - (a + t * ab)));
  }
  return best;
}

TEST(Rings, BulgeArcFittedWithinToleranceAndSpacing) {
  // A semicircle of radius 1 from (1, 0) to (-1, 0), counter-clockwise: bulge tan(pi / 4) = 1.
  const double spacing = 0.1, tol = 0.002;
  const auto pts = arc_points({1, 0}, {-1, 0}, 1.0, spacing, tol);
  ASSERT_GT(pts.size(), 20u);
  std::vector<core::Vec2> all{{1, 0}};
  all.insert(all.end(), pts.begin(), pts.end());
  all.push_back({-1, 0});
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_NEAR(norm(all[i]), 1.0, 1e-12);  // nodes on the circle
    EXPECT_GE(all[i].y, -1e-12);            // counter-clockwise: the upper half
    if (i + 1 < all.size()) {
      const core::Vec2 mid = 0.5 * (all[i] + all[i + 1]);
      EXPECT_LE(norm(all[i + 1] - all[i]), spacing + 1e-12);
      EXPECT_LE(1.0 - norm(mid), tol + 1e-12);  // sagitta: chord's deviation from the arc
    }
  }
  // Negative bulge: clockwise, the lower half.
  for (const core::Vec2& p : arc_points({1, 0}, {-1, 0}, -1.0, spacing, tol)) EXPECT_LE(p.y, 1e-12);
}

TEST(Rings, DenseCurveSimplifiedWithinTolerance) {
  // A circle of radius 2 sampled every ~6 mm (the export of a curved wall).
  Polyline pl{"7", {}, {}, {}};
  for (int k = 0; k < 2000; ++k) {
    const double a = 2 * std::numbers::pi * k / 2000;
    pl.points.push_back({2 * std::cos(a), 2 * std::sin(a)});
    pl.lines.push_back(k + 1);
  }
  FitOptions fit;
  fit.tolerance_m = 0.005;
  const NamedRing r = fit_ring(pl, fit, "c.csv");
  EXPECT_LT(r.ring.size(), 200u);
  EXPECT_GT(r.ring.size(), 20u);
  for (const core::Vec2& p : pl.points)
    EXPECT_LE(distance_to_ring(p, r.ring), fit.tolerance_m + 1e-9);
  EXPECT_GT(signed_area(r.ring), 0);
}

TEST(Rings, RepairsDuplicatesClosureAndOrientation) {
  Polyline pl{"w", {{0, 0}, {0, 1}, {0, 1}, {2, 1}, {2, 0}, {0.004, 0.0}}, {}, {3, 4, 5, 6, 7, 8}};
  const NamedRing r = fit_ring(pl, FitOptions{}, "w.csv");
  EXPECT_EQ(r.ring.size(), 4u);       // duplicate and closing vertex dropped
  EXPECT_GT(signed_area(r.ring), 0);  // clockwise input reversed
  EXPECT_EQ(r.line, 3);
}

TEST(Rings, RefusesWhatCannotBeRepaired) {
  auto expect_error = [](Polyline pl, const std::string& needle) {
    try {
      fit_ring(pl, FitOptions{}, "walls.csv");
      ADD_FAILURE() << "no error";
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error({"P2", {{0, 0}, {1, 1}}, {}, {10, 11}},
               "walls.csv:10: polyline P2 has 2 distinct points");
  expect_error({"L", {{0, 0}, {1, 1}, {2, 2}}, {}, {1, 2, 3}}, "no area");
  // A bow tie: edges (0,0)-(2,2) and (2,0)-(0,2) cross at (1, 1).
  expect_error({"bow", {{0, 0}, {2, 2}, {2, 0}, {0, 2}}, {}, {5, 6, 7, 8}},
               "polyline bow intersects itself at (1, 1)");
}

TEST(Rings, SweepFindsTheSamePairAsAllPairs) {
  // Random 12-gons (many self-intersecting): the sweep's pair is the least pair that touches.
  std::uint32_t seed = 12345;
  auto rnd = [&] {
    seed = seed * 1664525u + 1013904223u;
    return double(seed >> 8) / double(1u << 24);
  };
  int crossing = 0;
  for (int trial = 0; trial < 300; ++trial) {
    artifacts::Ring r;
    for (int k = 0; k < 12; ++k) r.push_back({std::round(rnd() * 8), std::round(rnd() * 8)});
    std::optional<std::pair<std::size_t, std::size_t>> expect;
    const std::size_t n = r.size();
    for (std::size_t i = 0; i < n && !expect; ++i)
      for (std::size_t j = i + 1; j < n && !expect; ++j) {
        if (j == i + 1 || (i == 0 && j == n - 1)) continue;
        artifacts::Ring two{r[i], r[(i + 1) % n], r[j], r[(j + 1) % n]};
        // Edges 0 and 2 of `two` are the pair; a 4-ring tests exactly that pair.
        if (const auto x = find_self_intersection(two); x && x->edge_a == 0 && x->edge_b == 2)
          expect = std::pair{i, j};
      }
    const auto got = find_self_intersection(r);
    ASSERT_EQ(got.has_value(), expect.has_value()) << trial;
    if (got) {
      ++crossing;
      EXPECT_EQ(got->edge_a, expect->first) << trial;
      EXPECT_EQ(got->edge_b, expect->second) << trial;
    }
  }
  EXPECT_GT(crossing, 100);
}

TEST(Rings, LongSmoothRingIsSimplifiedWithinTolerance) {
  // The polygon: 200 000 vertices 10 cm apart on a 3.18 km circle (no segment shorter
  // than the node spacing, so nothing is a "dense run"); within 1 cm it needs ~1 300.
  const int n = 200000;
  const double radius = n * 0.1 / (2 * std::numbers::pi);
  Polyline pl{"big", {}, {}, {}};
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    pl.points.push_back({radius * std::cos(a), radius * std::sin(a)});
  }
  pl.lines.push_back(2);
  FitOptions opt;
  const NamedRing r = fit_ring(pl, opt, "big.csv");
  EXPECT_LT(r.ring.size(), 3000u);
  EXPECT_GT(r.ring.size(), 500u);
  for (int k = 0; k < n; k += 997)
    ASSERT_LE(distance_to_ring(pl.points[std::size_t(k)], r.ring), opt.tolerance_m + 1e-9) << k;
  // Real corners stay: a square keeps its four.
  const NamedRing sq = fit_ring({"sq", {{0, 0}, {4, 0}, {4, 3}, {0, 3}}, {}, {1}}, opt, "sq.csv");
  EXPECT_EQ(sq.ring.size(), 4u);
}

TEST(Rings, ImplausibleFitOptionsAreRefused) {
  FitOptions o;
  o.tolerance_m = 0;
  EXPECT_THROW(o.validate(), core::Error);
  o.tolerance_m = 5;  // 5 m: meant in mm
  EXPECT_THROW(o.validate(), core::Error);
  o = FitOptions{};
  o.spacing_m = 1e9;
  EXPECT_THROW(o.validate(), core::Error);
}

}  // namespace
}  // namespace floorcast::maptools
