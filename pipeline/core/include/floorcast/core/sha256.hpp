#pragma once
// SHA-256 (FIPS 180-4), used for the provenance hashes artifacts carry: a consumer compares the
// hash its producer recorded with the hash of what it has, and refuses a stale file.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace floorcast::core {

class Sha256 {
 public:
  Sha256();
  Sha256& update(const void* data, std::size_t size);
  Sha256& update(std::string_view s) { return update(s.data(), s.size()); }
  std::array<std::uint8_t, 32> digest();  // finalises; the object must not be updated again
  std::string hex_digest();

 private:
  void block(const std::uint8_t* p);
  std::array<std::uint32_t, 8> h_;
  std::array<std::uint8_t, 64> buf_{};
  std::size_t buf_len_ = 0;
  std::uint64_t total_ = 0;
};

std::string sha256_hex(std::string_view bytes);
// Hash of a file's contents; throws floorcast::core::Error naming the file if it can't be read.
std::string sha256_file(const std::filesystem::path& path);

}  // namespace floorcast::core
