#pragma once
// The one read-only view of a ray table: what the runtime (the filter, sensor calibration) and
// the tests read, whatever owns the bytes. RayTable (the mmapped rays.h5) produces one; tests
// build one over vectors they filled. Non-owning: the storage must outlive the view.
//
// Layouts it describes: one contiguous run of angle_count stored values per cell (theta
// innermost), plus one cast-mask byte per cell; the runs either row-major in one buffer (the
// dense table, mapped) or in the decompressed tiles of a TileCache (the compact table). The
// sensor models touch a table once per particle (cell_of, was_cast, cell_run) and read the run
// directly per beam: the layout is one predictable branch per particle, no call per beam.
#include <atomic>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "floorcast/artifacts/tile_cache.hpp"
#include "floorcast/core/angle_bins.hpp"
#include "floorcast/core/error.hpp"
#include "floorcast/core/fast_math.hpp"
#include "floorcast/core/geometry.hpp"
#include "floorcast/core/range_source.hpp"

namespace floorcast::artifacts {

// First-touch verification of a stored table's blocks (RayTable's checksums, docs/formats.md):
// block b holds cells [b << shift, (b + 1) << shift). The view asks for a block's check the first
// time one of its cells is read; the flag it tests after that is one load per lookup, per
// particle in the filter, not per beam.
class BlockCheck {
 public:
  virtual ~BlockCheck() = default;
  // Verifies block `block` and sets verified(block); throws core::Error naming the file and the
  // cells when the block does not match its checksum or the file shrank.
  virtual void verify_block(std::size_t block) const = 0;
};

class RayTableView final : public core::RangeSource {
 public:
  // Throws unless range_scale_m and max_range_m are > 0 and finite and both pointers are set.
  // ranges: cell_count * angle_count values; cast_mask: cell_count bytes (1 = cast, free).
  RayTableView(core::GridGeometry geometry, core::AngleBins angles, double range_scale_m,
               double max_range_m, const std::uint16_t* ranges, const std::uint8_t* cast_mask)
      : RayTableView(geometry, angles, range_scale_m, max_range_m, cast_mask) {
    if (ranges == nullptr) core::fail("ray table view: no ranges");
    u16_ = ranges;
  }
  RayTableView(core::GridGeometry geometry, core::AngleBins angles, double range_scale_m,
               double max_range_m, const std::uint8_t* ranges, const std::uint8_t* cast_mask)
      : RayTableView(geometry, angles, range_scale_m, max_range_m, cast_mask) {
    if (ranges == nullptr) core::fail("ray table view: no ranges");
    u8_ = ranges;
  }

  const core::GridGeometry& geometry() const { return geometry_; }
  const core::AngleBins& angles() const { return angles_; }
  double range_scale_m() const { return range_scale_m_; }  // metres per stored unit
  double max_range_m() const { return max_range_m_; }      // stored ranges are capped here
  bool is_u16() const { return u16_ != nullptr || (tiles_ != nullptr && tiles_->layout().u16); }
  bool is_compact() const { return tiles_ != nullptr; }
  const TileCache* tiles() const { return tiles_; }

  // The compact layout: runs come from `tiles` (outliving the view), in the encoding its layout
  // names. Throws unless the cache's geometry and run size are the view's.
  RayTableView(core::GridGeometry geometry, core::AngleBins angles, double range_scale_m,
               double max_range_m, const TileCache* tiles, const std::uint8_t* cast_mask)
      : RayTableView(geometry, angles, range_scale_m, max_range_m, cast_mask) {
    if (tiles == nullptr) core::fail("ray table view: no tiles");
    const TileCache::Layout& l = tiles->layout();
    if (l.rows != geometry.rows() || l.cols != geometry.cols() ||
        l.cell_bytes != std::size_t(angles.count()) * (l.u16 ? 2 : 1))
      core::fail("ray table view: the tiles' layout does not match the table's geometry");
    tiles_ = tiles;
  }

  // Makes every read of a cell's ranges verify its block first (RayTable does this). verified:
  // one flag per block, owned with `check`, both outliving the view.
  void check_blocks_on_first_touch(const BlockCheck* check,
                                   const std::atomic<std::uint8_t>* verified,
                                   unsigned block_shift) {
    check_ = check;
    verified_ = verified;
    block_shift_ = block_shift;
  }

  // --- Per cell -------------------------------------------------------------------------
  bool was_cast(std::size_t cell) const { return cast_mask_[cell] != 0; }
  const std::uint8_t* cast_mask() const { return cast_mask_; }
  // One cell's contiguous run of angle_count values (nullptr for the other encoding).
  const std::uint16_t* u16_cell(std::size_t cell) const {
    if (tiles_ != nullptr)
      return tiles_->layout().u16 ? reinterpret_cast<const std::uint16_t*>(tiles_->cell_bytes(cell))
                                  : nullptr;
    touch(cell);
    return u16_ ? u16_ + cell * std::size_t(angles_.count()) : nullptr;
  }
  const std::uint8_t* u8_cell(std::size_t cell) const {
    if (tiles_ != nullptr) return tiles_->layout().u16 ? nullptr : tiles_->cell_bytes(cell);
    touch(cell);
    return u8_ ? u8_ + cell * std::size_t(angles_.count()) : nullptr;
  }
  // The run as T (uint16_t or uint8_t, the stored encoding: is_u16()). The hot loops dispatch
  // on the encoding once per batch and read the run typed.
  template <class T>
  const T* cell_run(std::size_t cell) const {
    if constexpr (std::is_same_v<T, std::uint16_t>)
      return u16_cell(cell);
    else
      return u8_cell(cell);
  }
  // Raw stored value and range in metres (no bounds checks: hot path).
  std::uint32_t raw(std::size_t cell, int k) const {
    if (tiles_ != nullptr) {
      const std::uint8_t* run = tiles_->cell_bytes(cell);
      return tiles_->layout().u16 ? reinterpret_cast<const std::uint16_t*>(run)[k] : run[k];
    }
    touch(cell);
    const std::size_t i = cell * std::size_t(angles_.count()) + std::size_t(k);
    return u16_ ? u16_[i] : u8_[i];
  }
  double range_m(std::size_t cell, int k) const { return raw(cell, k) * range_scale_m_; }
  double range_m(core::CellIndex c, int k) const { return range_m(geometry_.linear(c), k); }

  // --- Points and headings to cells and bins (the filter's and calibration's arithmetic) ----
  // The linear index of the cell holding (x, y) in the map frame, or -1 off the grid. Divisions,
  // not multiplications by 1/res: the same cell as core::GridGeometry::cell_of on a cell edge.
  std::ptrdiff_t cell_of(double x, double y) const {
    const core::Vec2 o = geometry_.origin_m();
    const double res = geometry_.resolution_m();
    const double fc = core::fast_floor((x - o.x) / res), fr = core::fast_floor((y - o.y) / res);
    if (!(fr >= 0 && fr < geometry_.rows() && fc >= 0 && fc < geometry_.cols())) return -1;
    return std::ptrdiff_t(std::size_t(fr) * std::size_t(geometry_.cols()) + std::size_t(fc));
  }
  std::ptrdiff_t cell_of(core::Vec2 p) const { return cell_of(p.x, p.y); }
  // A bearing relative to bin 0's heading, in bins: theta mod 2 pi / step, in [0, count).
  double bins_of_bearing(double theta_rad) const {
    double b = core::heading_0_2pi(theta_rad) * (1.0 / angles_.step_rad());
    if (b >= angles_.count()) b -= angles_.count();
    return b;
  }
  // A map-frame heading in bins, + 0.5 so that truncating (base + offset) rounds to the nearest
  // bin; in [0, count). Bin of a beam = int(base + bins_of_bearing(bearing)) mod count.
  double bin_base(double heading_rad) const {
    double base =
        core::heading_0_2pi(heading_rad - angles_.angle0_rad()) * (1.0 / angles_.step_rad()) + 0.5;
    if (base >= angles_.count()) base -= angles_.count();
    return base;
  }
  // The bin nearest to a map-frame heading, in [0, count).
  int nearest_bin(double heading_rad) const { return int(bin_base(heading_rad)); }

  // core::RangeSource: the stored range of the cell holding `origin` (ranges are cast from cell
  // centres, so this is exact to the table's resolution) in the nearest bin; 0 off the grid or
  // in a cell that was not cast (an obstacle).
  double range_m(core::Vec2 origin, double theta_rad) const override {
    const std::ptrdiff_t cell = cell_of(origin);
    if (cell < 0 || !was_cast(std::size_t(cell))) return 0.0;
    const double r = range_m(std::size_t(cell), nearest_bin(theta_rad));
    return r < max_range_m_ ? r : max_range_m_;
  }

 private:
  void touch(std::size_t cell) const {
    if (verified_ != nullptr) {
      const std::size_t b = cell >> block_shift_;
      if (verified_[b].load(std::memory_order_acquire) == 0) [[unlikely]]
        check_->verify_block(b);
    }
  }

  RayTableView(core::GridGeometry geometry, core::AngleBins angles, double range_scale_m,
               double max_range_m, const std::uint8_t* cast_mask)
      : geometry_(geometry),
        angles_(angles),
        range_scale_m_(range_scale_m),
        max_range_m_(max_range_m),
        cast_mask_(cast_mask) {
    if (!(range_scale_m > 0) || !std::isfinite(range_scale_m) || !(max_range_m > 0) ||
        !std::isfinite(max_range_m))
      core::fail("ray table view: range scale ", range_scale_m, " m or max range ", max_range_m,
                 " m is not positive and finite");
    if (cast_mask == nullptr) core::fail("ray table view: no cast mask");
  }

  core::GridGeometry geometry_;
  core::AngleBins angles_;
  double range_scale_m_;
  double max_range_m_;
  const std::uint16_t* u16_ = nullptr;  // dense: exactly one of u16_ / u8_ is set
  const std::uint8_t* u8_ = nullptr;
  const std::uint8_t* cast_mask_;
  const TileCache* tiles_ = nullptr;  // set: the compact layout (u16_ / u8_ unset)
  const BlockCheck* check_ = nullptr;
  const std::atomic<std::uint8_t>* verified_ = nullptr;  // null: nothing to check (test views)
  unsigned block_shift_ = 0;
};

// What a table must offer the sensor models' hot loops: per particle a cell and its run, per beam
// a plain load from the run.
template <class T>
concept CellRunTable = requires(const T& t, std::size_t cell, double x) {
  { t.geometry() } -> std::convertible_to<const core::GridGeometry&>;
  { t.angles() } -> std::convertible_to<const core::AngleBins&>;
  { t.cell_of(x, x) } -> std::same_as<std::ptrdiff_t>;
  { t.was_cast(cell) } -> std::same_as<bool>;
  { t.bin_base(x) } -> std::same_as<double>;
  { t.bins_of_bearing(x) } -> std::same_as<double>;
};
static_assert(CellRunTable<RayTableView>);

}  // namespace floorcast::artifacts
