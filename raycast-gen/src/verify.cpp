#include "floorcast/raycast/verify.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "floorcast/core/error.hpp"
#include "floorcast/raycast/cast_table.hpp"

namespace floorcast::raycast {

std::string VerifyReport::text() const {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "samples %zu (grazing a corner, excluded: %zu)\n"
                "within %.4f mm: %zu (%.4f%%, required %.2f%%)\n"
                "|error| p50 %.4f mm, p90 %.4f mm, p99 %.4f mm, p99.9 %.4f mm, max %.4f mm\n"
                "cast mask mismatches: %zu, non-zero entries in cells not cast: %zu\n"
                "%s\n",
                samples, grazing, allowed_m * 1e3, within, 100.0 * fraction_within(),
                100.0 * required_fraction, p50 * 1e3, p90 * 1e3, p99 * 1e3, p999 * 1e3,
                max_error_m * 1e3, mask_mismatches, uncast_nonzero, passed() ? "PASS" : "FAIL");
  return buf;
}

VerifyReport verify_table(const artifacts::RayTable& table, const artifacts::OccupancyGrid& grid,
                          const std::vector<artifacts::PolygonWithHoles>& polygons,
                          const VerifyOptions& vo) {
  const artifacts::RayTableMeta& meta = table.meta();
  // Every block against its CRC-32C (and its values against the max range) first: a corrupt
  // table is an error, whatever the sampled entries say.
  table.verify_all();
  if (grid.content_sha256() != meta.grid_sha256)
    throw core::StaleArtifactError(core::str_cat(
        table.path().string(), ": was cast from another grid (grid_sha256 ", meta.grid_sha256,
        ", this grid is ", grid.content_sha256(), "): rebuild it with raycast-gen --grid ..."));
  CastOptions o;
  o.resolution_m = meta.geometry.resolution_m();
  o.angle_count = meta.angles.count();
  o.max_range_m = meta.max_range_m;
  o.border = casters::border_from_string(meta.border);
  o.encoding = meta.encoding;
  o.geometry = geometry_source_from_string(meta.geometry_source);
  o.polygons = polygons;
  o.caster = CasterKind::Reference;
  const artifacts::RayTableMeta expect = table_meta(grid, o);
  if (!(expect.geometry == meta.geometry))
    throw core::StaleArtifactError(core::str_cat(
        table.path().string(), ": its lattice does not match the grid's: rebuild it"));
  // The cast rule, recomputed for every cell.
  const TableCaster rule(grid, o);
  VerifyReport rep;
  rep.required_fraction = vo.required_fraction;
  rep.allowed_m = meta.range_scale_m / 2 + 0.0005;
  std::vector<std::size_t> cast_cells;
  const std::size_t A = std::size_t(meta.angles.count());
  for (std::size_t i = 0; i < meta.geometry.cell_count(); ++i) {
    if ((rule.cast_mask()[i] != 0) != table.view().was_cast(i)) ++rep.mask_mismatches;
    if (table.view().was_cast(i)) {
      cast_cells.push_back(i);
    } else {
      for (std::size_t k = 0; k < A; ++k) rep.uncast_nonzero += table.view().raw(i, int(k)) != 0;
    }
  }
  if (cast_cells.empty() || vo.samples == 0) return rep;

  std::mt19937_64 rng(vo.seed);
  std::uniform_int_distribution<std::size_t> pick_cell(0, cast_cells.size() - 1);
  std::uniform_int_distribution<int> pick_k(0, int(A) - 1);
  struct Sample {
    std::size_t cell;
    int k;
    double error = 0;
    bool grazing = false;
    double stored = 0;
  };
  std::vector<Sample> samples(vo.samples);
  for (auto& s : samples) s = {cast_cells[pick_cell(rng)], pick_k(rng)};
  // The stored values on this thread, in cell order: a compact table's tile cache serves one
  // thread, and in cell order each tile is decompressed once whatever the cache's budget.
  {
    std::vector<std::size_t> order(samples.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return samples[a].cell < samples[b].cell; });
    for (std::size_t i : order)
      samples[i].stored = table.view().range_m(samples[i].cell, samples[i].k);
  }
  const auto ref = reference_caster(grid, o);
  tbb::parallel_for(std::size_t(0), samples.size(), [&](std::size_t i) {
    Sample& s = samples[i];
    const core::Vec2 p = meta.geometry.cell_center(meta.geometry.cell_at(s.cell));
    const double th = meta.angles.angle(s.k);
    const double exact = ref->range_m(p, th);
    s.error = std::abs(s.stored - exact);
    if (s.error > rep.allowed_m) {
      const core::Vec2 side{-std::sin(th) * vo.graze_m, std::cos(th) * vo.graze_m};
      const double a = ref->range_m(p + side, th), b = ref->range_m(p - side, th);
      s.grazing = std::max(std::abs(a - exact), std::abs(b - exact)) > rep.allowed_m;
    }
  });
  std::vector<double> errors;
  for (const auto& s : samples) {
    ++rep.samples;
    if (s.grazing) {
      ++rep.grazing;
      continue;
    }
    errors.push_back(s.error);
    rep.within += s.error <= rep.allowed_m;
  }
  std::sort(errors.begin(), errors.end());
  auto pct = [&](double q) {
    return errors.empty()
               ? 0.0
               : errors[std::min(errors.size() - 1, std::size_t(q * double(errors.size())))];
  };
  rep.p50 = pct(0.5), rep.p90 = pct(0.9), rep.p99 = pct(0.99), rep.p999 = pct(0.999);
  rep.max_error_m = errors.empty() ? 0.0 : errors.back();
  return rep;
}

}  // namespace floorcast::raycast
