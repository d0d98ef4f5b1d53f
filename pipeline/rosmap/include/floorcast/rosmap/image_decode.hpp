#pragma once
// Decoding raster input safely: the header is probed first (probe_image_header refuses absurd
// sizes before any pixel buffer exists), then OpenCV decodes, and the result must have the size
// the header declared. Shared by the ROS map reader and map-tools' CAD print reader.
// OpenCV is PRIVATE to rosmap, so the result is a plain image: its pixel buffer is the
// decoder's own (no copy), held behind an opaque pointer.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

namespace floorcast::rosmap {

// A decoded raster: height() rows, top row first, of width() pixels, each channels() interleaved
// samples (1 gray, 3 BGR, 4 BGRA: the decoder's order) of bytes_per_sample() bytes (1, or 2 in
// native byte order). Rows start row_bytes() apart. Owns its pixels (shared on copy).
class DecodedImage {
 public:
  DecodedImage() = default;

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  int bytes_per_sample() const { return bytes_per_sample_; }
  std::size_t row_bytes() const { return row_bytes_; }
  // Mutable: a reader may convert the samples in place (the buffer is not shared with a cache).
  std::uint8_t* row(int r) { return data_ + std::size_t(r) * row_bytes_; }
  const std::uint8_t* row(int r) const { return data_ + std::size_t(r) * row_bytes_; }

 private:
  friend DecodedImage decode_image_checked(const std::string& bytes, const std::string& name);
  struct Pixels;  // the decoder's buffer (image_decode.cpp)
  std::shared_ptr<Pixels> pixels_;
  std::uint8_t* data_ = nullptr;
  int width_ = 0, height_ = 0, channels_ = 0, bytes_per_sample_ = 0;
  std::size_t row_bytes_ = 0;
};

// Returns the image as stored (8 or 16 bit, 1, 3 or 4 channels; a gray+alpha image comes back
// as BGRA). Throws floorcast::core::Error naming `name` when the bytes are not a supported image,
// are too large, corrupt or truncated, or use a sample type other than 8 or 16 bit unsigned.
DecodedImage decode_image_checked(const std::string& bytes, const std::string& name);

}  // namespace floorcast::rosmap
