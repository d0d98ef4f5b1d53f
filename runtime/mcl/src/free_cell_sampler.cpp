#include "floorcast/mcl/free_cell_sampler.hpp"

#include <algorithm>

#include "floorcast/core/error.hpp"

namespace floorcast::mcl {

FreeCellSampler::FreeCellSampler(const artifacts::RayTableView& table)
    : mask_(table.cast_mask()), cells_(table.geometry().cell_count()) {
  before_.reserve((cells_ + kBlockCells - 1) / kBlockCells);
  for (std::size_t b = 0; b < cells_; b += kBlockCells) {
    before_.push_back(total_);
    const std::size_t end = std::min(cells_, b + kBlockCells);
    std::uint64_t n = 0;
    for (std::size_t i = b; i < end; ++i) n += mask_[i] != 0;
    total_ += n;
  }
}

std::size_t FreeCellSampler::cell(std::uint64_t k) const {
  if (k >= total_) core::fail("free cell ", k, " of ", total_);
  // The last block whose running count is <= k holds the k-th free cell.
  const auto it = std::upper_bound(before_.begin(), before_.end(), k) - 1;
  std::uint64_t left = k - *it;
  const std::size_t start = std::size_t(it - before_.begin()) * kBlockCells;
  const std::size_t end = std::min(cells_, start + kBlockCells);
  for (std::size_t i = start; i < end; ++i)
    if (mask_[i] != 0 && left-- == 0) return i;
  core::fail("free cell sampler: block counts disagree with the mask");  // unreachable
}

}  // namespace floorcast::mcl
