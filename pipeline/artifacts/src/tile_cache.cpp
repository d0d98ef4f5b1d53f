#include "floorcast/artifacts/tile_cache.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "floorcast/core/crc32c.hpp"
#include "floorcast/core/error.hpp"

namespace floorcast::artifacts {

struct TileCache::Zstd {
  ZSTD_DCtx* d = ZSTD_createDCtx();
  ~Zstd() { ZSTD_freeDCtx(d); }
};

TileCache::TileCache(std::string path, Layout layout, std::vector<TileExtent> extents,
                     std::size_t budget_bytes)
    : path_(std::move(path)), layout_(layout), extents_(std::move(extents)) {
  const int tc = layout_.tile_cells;
  if (tc < 1 || (tc & (tc - 1)) != 0)
    core::fail(path_, ": tile size ", tc, " is not a power of two");
  while ((1 << shift_) < tc) ++shift_;
  mask_ = std::uint32_t(tc - 1);
  tiles_per_row_ = std::size_t((layout_.cols + tc - 1) / tc);
  const std::size_t tile_rows = std::size_t((layout_.rows + tc - 1) / tc);
  if (extents_.size() != tile_rows * tiles_per_row_)
    core::fail(path_, ": ", extents_.size(), " tile extents, expected ",
               tile_rows * tiles_per_row_);
  tile_bytes_ = std::size_t(tc) * std::size_t(tc) * layout_.cell_bytes;
  for (const TileExtent& e : extents_) {
    if (e.bytes == 0) continue;
    ++stored_;
    compressed_ += e.bytes;
    scratch_bytes_ = std::max<std::size_t>(scratch_bytes_, e.bytes);
  }
  slots_ = std::min(stored_, std::max<std::size_t>(2, budget_bytes / tile_bytes_));
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) core::fail(path_, ": cannot open: ", std::strerror(errno));
  slot_of_.assign(extents_.size(), -1);
  tile_in_.assign(slots_, -1);
  ref_.assign(slots_, 0);
  checked_.assign(extents_.size(), 0);
  // Uninitialised: pages are touched as slots fill, so a large budget costs nothing unused.
  data_.reset(new std::uint8_t[slots_ * tile_bytes_ + 1]);
  scratch_.reset(new std::uint8_t[scratch_bytes_ + 1]);
  zeros_.reset(new std::uint8_t[tile_bytes_]());
  zstd_ = std::make_unique<Zstd>();
  if (zstd_->d == nullptr) core::fail(path_, ": cannot create a zstd decompression context");
}

TileCache::~TileCache() {
  if (fd_ >= 0) ::close(fd_);
}

void TileCache::read_tile(std::size_t t, std::uint8_t* out) const {
  if (t >= extents_.size())
    core::fail(path_, ": tile ", t, " is outside the table's ", extents_.size());
  const TileExtent& e = extents_[t];
  const std::size_t tc = std::size_t(layout_.tile_cells);
  const std::size_t r0 = t / tiles_per_row_ * tc, c0 = t % tiles_per_row_ * tc;
  auto where = [&] {
    return core::str_cat("tile ", t, " (cells at rows ", r0, " .. ", r0 + tc - 1, ", cols ", c0,
                         " .. ", c0 + tc - 1, ")");
  };
  if (e.bytes == 0) {
    std::memset(out, 0, tile_bytes_);
    return;
  }
  // The file may have been replaced in place since open (cp over it): a short read, not SIGBUS.
  std::size_t got = 0;
  while (got < e.bytes) {
    const ssize_t n = ::pread(fd_, scratch_.get() + got, e.bytes - got, off_t(e.offset + got));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      core::fail(path_, ": ", where(), ": cannot read its ", e.bytes, " bytes at offset ", e.offset,
                 n < 0 ? ": " : " (the file is shorter: truncated or replaced in place)",
                 n < 0 ? std::strerror(errno) : "");
    got += std::size_t(n);
  }
  const unsigned long long content = ZSTD_getFrameContentSize(scratch_.get(), e.bytes);
  if (content != tile_bytes_)
    core::fail(path_, ": ", where(), " declares ",
               content == ZSTD_CONTENTSIZE_ERROR     ? std::string("no valid zstd frame")
               : content == ZSTD_CONTENTSIZE_UNKNOWN ? std::string("no content size")
                                                     : core::str_cat(content, " bytes"),
               ", expected ", tile_bytes_, ": corrupt table; rebuild it (make floors)");
  const std::size_t n = ZSTD_decompressDCtx(zstd_->d, out, tile_bytes_, scratch_.get(), e.bytes);
  if (ZSTD_isError(n) || n != tile_bytes_)
    core::fail(path_, ": ", where(), " does not decompress",
               ZSTD_isError(n) ? core::str_cat(" (", ZSTD_getErrorName(n), ")")
                               : core::str_cat(" to ", tile_bytes_, " bytes (", n, ")"),
               ": corrupt table; rebuild it (make floors)");
  if (core::crc32c(out, tile_bytes_) != e.crc32c)
    core::fail(path_, ": ", where(),
               " does not match its CRC-32C: the table is corrupt or was modified; rebuild it "
               "(make floors)");
  std::uint32_t top = 0;
  if (layout_.u16) {
    for (std::size_t i = 0; i < tile_bytes_ / 2; ++i) {
      std::uint16_t v;
      std::memcpy(&v, out + 2 * i, 2);
      top = std::max<std::uint32_t>(top, v);
    }
  } else {
    for (std::size_t i = 0; i < tile_bytes_; ++i) top = std::max<std::uint32_t>(top, out[i]);
  }
  if (top > layout_.max_raw)
    core::fail(path_, ": ", where(), " holds a stored range of ", top,
               " units, beyond the max range's ", layout_.max_raw, ": corrupt table; rebuild it");
  checked_[t] = 1;
}

std::size_t TileCache::victim() const {
  if (filled_ < slots_) return filled_++;
  for (;;) {
    const std::size_t s = hand_;
    hand_ = hand_ + 1 == slots_ ? 0 : hand_ + 1;
    if (std::int32_t(s) == last_) continue;
    if (ref_[s] == 0) return s;
    ref_[s] = 0;
  }
}

const std::uint8_t* TileCache::load(std::size_t t) const {
  if (extents_[t].bytes == 0) return zeros_.get();
  const std::size_t s = victim();
  if (tile_in_[s] >= 0) slot_of_[std::size_t(tile_in_[s])] = -1;
  tile_in_[s] = -1;
  std::uint8_t* dst = data_.get() + s * tile_bytes_;
  read_tile(t, dst);  // throws before the slot is claimed: a bad tile is never served
  tile_in_[s] = std::int32_t(t);
  slot_of_[t] = std::int32_t(s);
  ref_[s] = 1;
  last_ = std::int32_t(s);
  ++loads_;
  return dst;
}

std::size_t TileCache::checked_count() const {
  std::size_t n = 0;
  for (std::uint8_t c : checked_) n += c;
  return n;
}

void TileCache::verify_all() const {
  for (std::size_t t = 0; t < extents_.size(); ++t)
    if (extents_[t].bytes != 0 && checked_[t] == 0) {
      if (slot_of_[t] >= 0) continue;  // served, so checked
      load(t);
    }
}

}  // namespace floorcast::artifacts
