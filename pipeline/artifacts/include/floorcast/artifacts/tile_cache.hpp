#pragma once
// The compact table's decompressed tiles (docs/formats.md#raysh5-compact): a fixed budget of
// slots, each holding one tile's tile_cells x tile_cells cells of angle_count values, filled on
// first touch from the file (read, zstd-decompressed, checked against the tile's CRC-32C and the
// max range) and recycled by CLOCK (second chance; Tanenbaum, Modern Operating Systems, 4th ed.,
// 3.4.5) when the budget is smaller than the stored tiles. When every stored tile fits the budget
// no slot is ever recycled: each tile is decompressed once, on first touch, and global
// localization touching all of them does not thrash.
//
// A hit is two loads and a store (slot of the tile, reference bit); a miss reads and decompresses
// into a slot and a scratch buffer allocated at open: no allocation per update. One thread uses a
// cache at a time (the filter's), like the filter itself; a run returned by a lookup stays valid
// until the next lookup (the slot filled last is never the next victim).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace floorcast::artifacts {

// Where a stored tile's compressed bytes are in the file.
struct TileExtent {
  std::uint64_t offset = 0;  // byte offset in the file
  std::uint32_t bytes = 0;   // 0: tile not stored (it holds no cast cell; its ranges are 0)
  std::uint32_t crc32c = 0;  // of the decompressed tile, as stored values
};

class TileCache {
 public:
  struct Layout {
    int rows = 1, cols = 1;        // the table's cells
    int tile_cells = 32;           // side of a tile in cells, a power of two
    std::size_t cell_bytes = 720;  // angle_count * bytes per range
    bool u16 = true;
    std::uint32_t max_raw = 0xFFFF;  // no stored value may exceed it
  };
  // path: the file (opened here, read with pread); extents: one per tile, row-major tiles;
  // budget_bytes: the decompressed tiles held at most (at least 2 slots, or every stored tile
  // when there are fewer).
  TileCache(std::string path, Layout layout, std::vector<TileExtent> extents,
            std::size_t budget_bytes);
  ~TileCache();
  TileCache(const TileCache&) = delete;
  TileCache& operator=(const TileCache&) = delete;

  const Layout& layout() const { return layout_; }
  std::size_t tile_bytes() const { return tile_bytes_; }
  std::size_t tile_count() const { return extents_.size(); }
  std::size_t stored_tiles() const { return stored_; }
  std::size_t slot_count() const { return slots_; }
  std::uint64_t compressed_bytes() const { return compressed_; }
  std::uint64_t loads() const { return loads_; }  // tiles decompressed so far
  std::size_t checked_count() const;              // stored tiles decompressed and checked so far
  bool holds_all() const { return slots_ >= stored_; }
  const std::vector<TileExtent>& extents() const { return extents_; }

  // The run of angle_count stored values of cell (row, col), as bytes (hot path: no checks).
  const std::uint8_t* cell_bytes(std::size_t cell) const {
    const auto cols = std::uint32_t(layout_.cols);
    const auto r = std::uint32_t(cell / cols), c = std::uint32_t(cell - std::size_t(r) * cols);
    const std::size_t t = std::size_t(r >> shift_) * tiles_per_row_ + (c >> shift_);
    const std::int32_t s = slot_of_[t];
    const std::uint8_t* base;
    if (s >= 0) [[likely]] {
      ref_[std::size_t(s)] = 1;
      base = data_.get() + std::size_t(s) * tile_bytes_;
    } else {
      base = load(t);
    }
    const std::uint32_t in = ((r & mask_) << shift_) + (c & mask_);
    return base + std::size_t(in) * layout_.cell_bytes;
  }

  // Decompresses and checks every stored tile not checked yet (raycast-gen verify): through the
  // slots, so the whole table need not fit the budget. Throws at the first bad one.
  void verify_all() const;
  // Decompresses tile t into out (tile_bytes()), checking it; throws core::Error naming the file,
  // the tile and its cells. For tools that walk the table (verify, the exactness tests).
  void read_tile(std::size_t t, std::uint8_t* out) const;

 private:
  const std::uint8_t* load(std::size_t t) const;
  std::size_t victim() const;

  std::string path_;
  Layout layout_;
  std::vector<TileExtent> extents_;
  int fd_ = -1;
  unsigned shift_ = 0;
  std::uint32_t mask_ = 0;
  std::size_t tiles_per_row_ = 0;
  std::size_t tile_bytes_ = 0;
  std::size_t stored_ = 0;
  std::size_t slots_ = 0;
  std::uint64_t compressed_ = 0;
  // Mutable: a lookup through a const view fills the cache.
  mutable std::vector<std::int32_t> slot_of_;        // per tile: its slot, or -1
  mutable std::vector<std::int32_t> tile_in_;        // per slot: its tile, or -1
  mutable std::vector<std::uint8_t> ref_;            // per slot: CLOCK reference bit
  mutable std::unique_ptr<std::uint8_t[]> data_;     // slots_ * tile_bytes_, touched as filled
  mutable std::unique_ptr<std::uint8_t[]> scratch_;  // one compressed tile
  std::size_t scratch_bytes_ = 0;
  mutable std::unique_ptr<std::uint8_t[]> zeros_;  // the tile of a tile not stored
  mutable std::size_t hand_ = 0, filled_ = 0;
  mutable std::int32_t last_ = -1;  // the slot filled last: never the next victim
  mutable std::uint64_t loads_ = 0;
  mutable std::vector<std::uint8_t> checked_;  // per tile: decompressed and checked once
  struct Zstd;
  std::unique_ptr<Zstd> zstd_;
};

}  // namespace floorcast::artifacts
