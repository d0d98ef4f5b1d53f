#pragma once
// The k-th free (cast) cell of a ray table without a list of every free cell: global
// localization and recovery injection draw uniformly over free space, and on a 300 x 300 m map
// at 5 cm (36 million cells) a list of free-cell indices alone is ~100 MB that the filter does
// not otherwise need. Instead: one running count per block of kBlockCells cells (8 bytes per
// 1024 cells, 280 kB for that map), a binary search for the block and a scan of that block's
// cast-mask bytes. The k-th free cell is the same cell the list held at index k, so a draw
// of k = rng.below(count()) picks the cell it always did.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "floorcast/artifacts/ray_table_view.hpp"

namespace floorcast::mcl {

class FreeCellSampler {
 public:
  static constexpr std::size_t kBlockCells = 1024;

  // Reads the whole cast mask once. The view's storage must outlive the sampler.
  explicit FreeCellSampler(const artifacts::RayTableView& table);

  std::uint64_t count() const { return total_; }  // free cells
  // The linear index of the k-th free cell in row-major order, k < count().
  std::size_t cell(std::uint64_t k) const;
  // Bytes this sampler holds (the per-block counts).
  std::size_t memory_bytes() const { return before_.capacity() * sizeof(std::uint64_t); }

 private:
  const std::uint8_t* mask_;
  std::size_t cells_;
  std::vector<std::uint64_t> before_;  // free cells before each block
  std::uint64_t total_ = 0;
};

}  // namespace floorcast::mcl
