#pragma once
#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>

namespace floorcast::core {

// Reads a whole file, refusing one larger than max_bytes before allocating. Errors name the file.
std::string read_file(const std::filesystem::path& path,
                      std::size_t max_bytes = std::size_t{1} << 30);

// Throws unless `output` is a different file from every existing input (same device and inode,
// so a hard link, a symlink or "./x" spelling of an input is caught; an output that does not
// exist yet is always fine). `option` names the output option in the message ("--out").
void refuse_output_over_input(const std::filesystem::path& output, std::string_view option,
                              std::initializer_list<std::filesystem::path> inputs);

}  // namespace floorcast::core
