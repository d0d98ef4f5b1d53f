#include "floorcast/casters/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>

namespace floorcast::casters {

namespace {

// Everything below is in source cell units relative to the grid's origin, in the canonical
// frame of the heading's octant: x' = +-x, y' = +-y, optionally swapped, so that the canonical
// direction D has D.x >= D.y >= 0. Wall runs have integer coordinates, cell centres
// half-integer ones: all exact in double.
struct VRun {
  double x, ylo, yhi;
};
struct HPortion {
  double y, xlo, xhi;
};
// A u-interval whose rays first hit a vertical run at x = c (v) or a horizontal one at y = c.
struct Piece {
  double lo, hi;
  bool v;
  double c;
  bool same(const Piece& o) const { return v == o.v && c == o.c; }
};

struct Octant {
  bool fx = false, fy = false, sw = false;
  int nc = 0;                        // canonical columns (source columns, or rows when swapped)
  double l0 = 0;                     // canonical x of column 0 (the largest); column j is at l0 - j
  std::vector<std::vector<VRun>> v;  // per strip (l0 - j, l0 - j + 1], sorted by ylo
  std::vector<std::vector<HPortion>> h;  // per strip, sorted by y
};

Octant make_octant(const std::vector<Segment>& segs, int rows, int cols, bool fx, bool fy,
                   bool sw) {
  Octant o;
  o.fx = fx, o.fy = fy, o.sw = sw;
  o.nc = sw ? rows : cols;
  const bool flag = sw ? fy : fx;  // reflection of the axis that becomes canonical x
  o.l0 = flag ? -0.5 : o.nc - 0.5;
  o.v.resize(std::size_t(o.nc));
  o.h.resize(std::size_t(o.nc));
  auto tf = [&](core::Vec2 p) {
    core::Vec2 q{fx ? -p.x : p.x, fy ? -p.y : p.y};
    return sw ? core::Vec2{q.y, q.x} : q;
  };
  for (const Segment& s : segs) {
    const core::Vec2 a = tf(s.a), b = tf(s.b);
    if (a.x == b.x) {
      const long j = std::lround(o.l0 + 0.5 - a.x);  // the strip holding the line x = a.x
      if (j < 0 || j >= o.nc) continue;              // behind every column: never hit
      o.v[std::size_t(j)].push_back({a.x, std::min(a.y, b.y), std::max(a.y, b.y)});
    } else {
      const double xa = std::min(a.x, b.x), xb = std::max(a.x, b.x);
      const long j0 = std::max(0L, std::lround(o.l0 + 0.5 - xb));
      const long j1 = std::min(long(o.nc) - 1, std::lround(o.l0 + 0.5 - xa));
      for (long j = j0; j <= j1; ++j) {
        const double lj = o.l0 - double(j);
        const double hi = j == 0 ? xb : std::min(xb, lj + 1.0);
        const double lo = std::max(xa, lj);
        if (hi > lo) o.h[std::size_t(j)].push_back({a.y, lo, hi});
      }
    }
  }
  for (auto& v : o.v) std::sort(v.begin(), v.end(), [](auto& p, auto& q) { return p.ylo < q.ylo; });
  for (auto& h : o.h) std::sort(h.begin(), h.end(), [](auto& p, auto& q) { return p.y < q.y; });
  return o;
}

void push(std::vector<Piece>& out, const Piece& p) {
  if (!(p.hi > p.lo)) return;
  if (!out.empty() && out.back().same(p) && out.back().hi >= p.lo) {
    out.back().hi = std::max(out.back().hi, p.hi);
    return;
  }
  out.push_back(p);
}

// The strip's own pieces: vertical runs (disjoint) and horizontal portions (disjoint for
// slope <= 1) resolved where they overlap by which is nearer (smaller canonical x) at the
// interval's midpoint; intervals are split where the two lines cross, so the choice is exact.
void strip_pieces(const std::vector<VRun>& vr, const std::vector<HPortion>& hr, double s,
                  std::vector<Piece>& vp, std::vector<Piece>& hp, std::vector<double>& cuts,
                  std::vector<Piece>& out) {
  vp.clear(), hp.clear(), cuts.clear(), out.clear();
  for (const VRun& v : vr) vp.push_back({v.ylo - s * v.x, v.yhi - s * v.x, true, v.x});
  if (s > 0)
    for (const HPortion& h : hr) hp.push_back({h.y - s * h.xhi, h.y - s * h.xlo, false, h.y});
  if (hp.empty()) {
    out = vp;
    return;
  }
  if (vp.empty()) {
    out = hp;
    return;
  }
  for (const Piece& p : vp) cuts.push_back(p.lo), cuts.push_back(p.hi);
  for (const Piece& p : hp) cuts.push_back(p.lo), cuts.push_back(p.hi);
  // Crossings: the horizontal line y = Y and the vertical x = X meet at u = Y - s X.
  for (const Piece& h : hp)
    for (const Piece& v : vp) {
      const double u = h.c - s * v.c;
      if (u > std::max(h.lo, v.lo) && u < std::min(h.hi, v.hi)) cuts.push_back(u);
    }
  std::sort(cuts.begin(), cuts.end());
  std::size_t iv = 0, ih = 0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1];
    if (!(b > a)) continue;
    const double m = 0.5 * (a + b);
    while (iv < vp.size() && vp[iv].hi < m) ++iv;
    while (ih < hp.size() && hp[ih].hi < m) ++ih;
    const bool has_v = iv < vp.size() && vp[iv].lo <= m;
    const bool has_h = ih < hp.size() && hp[ih].lo <= m;
    if (!has_v && !has_h) continue;
    const Piece* p = has_v ? &vp[iv] : &hp[ih];
    if (has_v && has_h && (hp[ih].c - m) / s < vp[iv].c) p = &hp[ih];
    push(out, {a, b, p->v, p->c});
  }
}

// out = s laid over p: s wherever it has a piece, p elsewhere.
void overlay(const std::vector<Piece>& s, const std::vector<Piece>& p, std::vector<Piece>& out) {
  out.clear();
  std::size_t si = 0, pi = 0;
  double pos = -std::numeric_limits<double>::infinity();
  while (si < s.size() || pi < p.size()) {
    if (si < s.size() && (pi == p.size() || s[si].lo <= std::max(p[pi].lo, pos))) {
      push(out, s[si]);
      pos = std::max(pos, s[si].hi);
      ++si;
      while (pi < p.size() && p[pi].hi <= pos) ++pi;
      continue;
    }
    const double lo = std::max(p[pi].lo, pos);
    double hi = p[pi].hi;
    if (si < s.size() && s[si].lo < hi) hi = s[si].lo;
    if (hi > lo) push(out, {lo, hi, p[pi].v, p[pi].c});
    pos = std::max(pos, hi);
    if (hi >= p[pi].hi) ++pi;
  }
}

}  // namespace

template <class T>
void sweep_table(const artifacts::OccupancyGrid& grid, const TableLattice& lat, Border border,
                 const std::vector<core::Vec2>& dirs, double max_range_m,
                 const std::vector<std::uint8_t>& mask, double encode_scale, T* out,
                 const ParallelFor& parallel) {
  const core::GridGeometry& g = grid.geometry();
  const double res = g.resolution_m();
  const core::Vec2 o = g.origin_m();
  std::vector<Segment> segs = grid_boundary_segments(grid, border);
  for (Segment& s : segs) {  // to integer cell units (exact: they are multiples of res)
    s.a = {std::round((s.a.x - o.x) / res), std::round((s.a.y - o.y) / res)};
    s.b = {std::round((s.b.x - o.x) / res), std::round((s.b.y - o.y) / res)};
  }
  Octant oct[8];
  for (int i = 0; i < 8; ++i)
    oct[i] = make_octant(segs, g.rows(), g.cols(), i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const int m = lat.factor, A = int(dirs.size());
  const core::GridGeometry& tg = lat.geometry;
  const double t_max = max_range_m / res;
  const double kMax = double(std::numeric_limits<T>::max());
  // The cast cells, listed per source column (for headings mostly along x, whose sweep lines
  // are columns) and per source row (the others), in increasing row / column order: each sweep
  // line's queries are one contiguous run. A cell's results go to dense[angle][ordinal], then a
  // block of kBlock angles is written to the table cell by cell in runs of kBlock values (and
  // zeros for the cells not cast), so every byte of the table is written once.
  struct Query {
    std::int32_t idx2, ord;
  };
  std::vector<std::int32_t> ordinal(tg.cell_count(), -1);
  std::int32_t cast = 0;
  for (std::size_t i = 0; i < tg.cell_count(); ++i)
    if (mask[i]) ordinal[i] = cast++;
  std::vector<std::vector<Query>> by_col(std::size_t(g.cols())), by_row(std::size_t(g.rows()));
  for (int r = 0; r < tg.rows(); ++r)
    for (int c = 0; c < tg.cols(); ++c) {
      const std::int32_t ord = ordinal[tg.linear({r, c})];
      const int sr = r * m + m / 2, sc = c * m + m / 2;  // the source cell of the centre
      if (ord < 0 || sr >= g.rows() || sc >= g.cols()) continue;
      by_col[std::size_t(sc)].push_back({sr, ord});
      by_row[std::size_t(sr)].push_back({sc, ord});
    }
  constexpr int kBlock = 16;
  const int blocks = (A + kBlock - 1) / kBlock;
  const std::function<void(int)> block = [&](int blk) {
    const int k0 = blk * kBlock, nb = std::min(kBlock, A - k0);
    // Uninitialised: every cast cell's entry of every angle is written below.
    std::unique_ptr<T[]> dense(new T[std::size_t(cast) * std::size_t(nb)]);
    std::vector<Piece> P, S, tmp, vp, hp;
    std::vector<double> cuts;
    for (int b = 0; b < nb; ++b) {
      T* row_out = dense.get() + std::size_t(b) * std::size_t(cast);
      const core::Vec2 d = dirs[std::size_t(k0 + b)];
      const bool fx = d.x < 0, fy = d.y<0, sw = std::abs(d.y)> std::abs(d.x);
      const Octant& oc = oct[int(fx) | (int(fy) << 1) | (int(sw) << 2)];
      const core::Vec2 D =
          sw ? core::Vec2{std::abs(d.y), std::abs(d.x)} : core::Vec2{std::abs(d.x), std::abs(d.y)};
      const double s = D.y / D.x;
      const bool flag = sw ? fy : fx;   // reflection of canonical x's axis
      const bool flag2 = sw ? fx : fy;  // and of canonical y's
      const auto& lines = sw ? by_row : by_col;
      P.clear();
      for (int j = 0; j < oc.nc; ++j) {
        strip_pieces(oc.v[std::size_t(j)], oc.h[std::size_t(j)], s, vp, hp, cuts, S);
        overlay(S, P, tmp);
        std::swap(P, tmp);
        const int idx = flag ? j : oc.nc - 1 - j;  // source column (row when swapped)
        const std::vector<Query>& qs = lines[std::size_t(idx)];
        if (qs.empty()) continue;
        const double lj = oc.l0 - double(j);
        std::size_t pi = 0;
        const std::size_t nq = qs.size();
        for (std::size_t qi = 0; qi < nq; ++qi) {
          const Query& q = qs[flag2 ? nq - 1 - qi : qi];  // canonical y ascending
          const double y = flag2 ? -(q.idx2 + 0.5) : q.idx2 + 0.5;
          const double u = y - s * lj;
          const double tol = 1e-12 * (1.0 + std::abs(u));
          while (pi < P.size() && P[pi].hi < u - tol) ++pi;
          double best = std::numeric_limits<double>::infinity();
          for (std::size_t c = pi; c < P.size() && c <= pi + 1 && P[c].lo <= u + tol; ++c)
            best = std::min(best, P[c].v ? (P[c].c - lj) / D.x : (P[c].c - y) / D.y);
          const double r = std::min(best, t_max) * res;
          // r >= 0: adding 0.5 and truncating rounds to nearest (no libm call in the hot loop).
          row_out[q.ord] = T(std::min(r / encode_scale + 0.5, kMax));
        }
      }
    }
    for (std::size_t i = 0; i < tg.cell_count(); ++i) {
      T* dst = out + i * std::size_t(A) + std::size_t(k0);
      const std::int32_t ord = ordinal[i];
      if (ord < 0) {
        std::fill_n(dst, nb, T(0));
        continue;
      }
      for (int b = 0; b < nb; ++b)
        dst[b] = dense[std::size_t(b) * std::size_t(cast) + std::size_t(ord)];
    }
  };
  if (parallel)
    parallel(blocks, block);
  else
    for (int blk = 0; blk < blocks; ++blk) block(blk);
}

template void sweep_table<std::uint16_t>(const artifacts::OccupancyGrid&, const TableLattice&,
                                         Border, const std::vector<core::Vec2>&, double,
                                         const std::vector<std::uint8_t>&, double, std::uint16_t*,
                                         const ParallelFor&);
template void sweep_table<std::uint8_t>(const artifacts::OccupancyGrid&, const TableLattice&,
                                        Border, const std::vector<core::Vec2>&, double,
                                        const std::vector<std::uint8_t>&, double, std::uint8_t*,
                                        const ParallelFor&);

}  // namespace floorcast::casters
