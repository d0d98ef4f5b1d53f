#pragma once
#include <cstddef>
#include <filesystem>
#include <string>

namespace floorcast::core {

// Reads a whole file, refusing one larger than max_bytes before allocating. Errors name the file.
std::string read_file(const std::filesystem::path& path,
                      std::size_t max_bytes = std::size_t{1} << 30);

}  // namespace floorcast::core
