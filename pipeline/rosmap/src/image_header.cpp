#include "floorcast/rosmap/image_header.hpp"

#include <cctype>
#include <cstring>

#include "floorcast/core/error.hpp"

namespace floorcast::rosmap {

const char* to_string(ImageFormat f) {
  switch (f) {
    case ImageFormat::Png:
      return "PNG";
    case ImageFormat::Bmp:
      return "BMP";
    case ImageFormat::Pnm:
      return "PNM";
  }
  return "?";
}

namespace {

std::uint32_t be32(std::string_view b, std::size_t at) {
  return (std::uint32_t(std::uint8_t(b[at])) << 24) |
         (std::uint32_t(std::uint8_t(b[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(b[at + 2])) << 8) | std::uint32_t(std::uint8_t(b[at + 3]));
}
std::uint32_t le32(std::string_view b, std::size_t at) {
  return std::uint32_t(std::uint8_t(b[at])) | (std::uint32_t(std::uint8_t(b[at + 1])) << 8) |
         (std::uint32_t(std::uint8_t(b[at + 2])) << 16) |
         (std::uint32_t(std::uint8_t(b[at + 3])) << 24);
}
std::uint16_t le16(std::string_view b, std::size_t at) {
  return std::uint16_t(std::uint8_t(b[at]) | (std::uint8_t(b[at + 1]) << 8));
}

void check_size(long long w, long long h, const std::string& name, std::size_t max_pixels) {
  if (w <= 0 || h <= 0)
    core::fail(name, ": image is ", w, " x ", h, " pixels: expected a non-empty image");
  if (w > kMaxImageSide || h > kMaxImageSide || std::size_t(w) * std::size_t(h) > max_pixels)
    core::fail(name, ": header declares ", w, " x ", h, " pixels, more than the ", max_pixels,
               " pixels accepted (refused before decoding)");
}

ImageHeader probe_png(std::string_view b, const std::string& name, std::size_t max_pixels) {
  // PNG: 8-byte signature, then the IHDR chunk: length, "IHDR", width, height (big-endian),
  // bit depth, colour type (ISO/IEC 15948, 11.2.2).
  if (b.size() < 33) core::fail(name, ": truncated PNG header (", b.size(), " bytes)");
  if (std::memcmp(b.data() + 12, "IHDR", 4) != 0)
    core::fail(name, ": PNG without IHDR chunk at byte 12");
  ImageHeader h;
  h.format = ImageFormat::Png;
  const std::uint32_t w = be32(b, 16), ht = be32(b, 20);
  check_size(w, ht, name, max_pixels);
  h.width = int(w);
  h.height = int(ht);
  h.bit_depth = std::uint8_t(b[24]);
  const int colour = std::uint8_t(b[25]);
  switch (colour) {
    case 0:
      h.channels = 1;
      break;
    case 2:
      h.channels = 3;
      break;
    case 3:
      h.channels = 1;
      h.palette = true;
      break;
    case 4:
      h.channels = 2;
      break;
    case 6:
      h.channels = 4;
      break;
    default:
      core::fail(name, ": PNG colour type ", colour, " at byte 25 is not valid");
  }
  if (h.bit_depth != 1 && h.bit_depth != 2 && h.bit_depth != 4 && h.bit_depth != 8 &&
      h.bit_depth != 16)
    core::fail(name, ": PNG bit depth ", h.bit_depth, " at byte 24 is not valid");
  return h;
}

ImageHeader probe_bmp(std::string_view b, const std::string& name, std::size_t max_pixels) {
  // BMP: 14-byte file header, then a DIB header whose first field is its size; 12 bytes for the
  // OS/2 BITMAPCOREHEADER (16-bit sizes), >= 40 for BITMAPINFOHEADER and later (32-bit sizes,
  // negative height = top-down rows).
  if (b.size() < 26) core::fail(name, ": truncated BMP header (", b.size(), " bytes)");
  const std::uint32_t dib = le32(b, 14);
  ImageHeader h;
  h.format = ImageFormat::Bmp;
  long long w = 0, ht = 0;
  if (dib == 12) {
    w = le16(b, 18);
    ht = le16(b, 20);
    h.bit_depth = le16(b, 24);
  } else if (dib >= 40) {
    if (b.size() < 30) core::fail(name, ": truncated BMP header (", b.size(), " bytes)");
    w = std::int32_t(le32(b, 18));
    ht = std::int32_t(le32(b, 22));
    if (ht < 0) ht = -ht;
    h.bit_depth = le16(b, 28);
  } else {
    core::fail(name, ": BMP DIB header size ", dib, " at byte 14 is not valid");
  }
  check_size(w, ht, name, max_pixels);
  h.width = int(w);
  h.height = int(ht);
  h.palette = h.bit_depth <= 8;
  h.channels = h.bit_depth == 32 ? 4 : (h.bit_depth <= 8 ? 1 : 3);
  return h;
}

ImageHeader probe_pnm(std::string_view b, const std::string& name, std::size_t max_pixels) {
  // Netpbm: "P<n>", then whitespace-separated width, height and (except for bitmaps) maxval,
  // with '#' comments running to the end of a line.
  const int kind = b[1] - '0';
  std::size_t i = 2;
  long long values[3] = {0, 0, 1};
  const int needed = (kind == 1 || kind == 4) ? 2 : 3;
  for (int k = 0; k < needed; ++k) {
    for (;;) {
      while (i < b.size() && std::isspace(static_cast<unsigned char>(b[i]))) ++i;
      if (i < b.size() && b[i] == '#') {
        while (i < b.size() && b[i] != '\n') ++i;
        continue;
      }
      break;
    }
    if (i >= b.size() || !std::isdigit(static_cast<unsigned char>(b[i])))
      core::fail(name, ": PNM header field ", k + 1, " at byte ", i, " is not a number");
    long long v = 0;
    while (i < b.size() && std::isdigit(static_cast<unsigned char>(b[i]))) {
      v = v * 10 + (b[i] - '0');
      if (v > (1LL << 40))
        core::fail(name, ": PNM header number at byte ", i, " is absurdly large");
      ++i;
    }
    values[k] = v;
  }
  check_size(values[0], values[1], name, max_pixels);
  if (values[2] < 1 || values[2] > 65535)
    core::fail(name, ": PNM maxval ", values[2], " is out of range 1..65535");
  ImageHeader h;
  h.format = ImageFormat::Pnm;
  h.width = int(values[0]);
  h.height = int(values[1]);
  h.channels = (kind == 3 || kind == 6) ? 3 : 1;
  h.bit_depth = (kind == 1 || kind == 4) ? 1 : (values[2] > 255 ? 16 : 8);
  return h;
}

}  // namespace

ImageHeader probe_image_header(std::string_view b, const std::string& name,
                               std::size_t max_pixels) {
  static const char kPngSig[8] = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
  if (b.size() >= 8 && std::memcmp(b.data(), kPngSig, 8) == 0)
    return probe_png(b, name, max_pixels);
  if (b.size() >= 2 && b[0] == 'B' && b[1] == 'M') return probe_bmp(b, name, max_pixels);
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6')
    return probe_pnm(b, name, max_pixels);
  if (b.empty()) core::fail(name, ": empty file: expected a PNG, BMP or PGM image");
  core::fail(name, ": not a PNG, BMP or PNM image (unrecognised signature in the first bytes)");
}

}  // namespace floorcast::rosmap
