#include "floorcast/core/file_io.hpp"

#include <fstream>

#include "floorcast/core/error.hpp"

namespace floorcast::core {

std::string read_file(const std::filesystem::path& path, std::size_t max_bytes) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) fail(path.string(), ": cannot read: ", ec.message());
  if (size > max_bytes)
    fail(path.string(), ": is ", size, " bytes, more than the ", max_bytes, " accepted");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), ": cannot open");
  std::string data(size, '\0');
  in.read(data.data(), std::streamsize(size));
  if (std::size_t(in.gcount()) != size) fail(path.string(), ": short read");
  return data;
}

}  // namespace floorcast::core

namespace floorcast::core {

void refuse_output_over_input(const std::filesystem::path& output, std::string_view option,
                              std::initializer_list<std::filesystem::path> inputs) {
  std::error_code ec;
  if (!std::filesystem::exists(output, ec)) return;
  for (const std::filesystem::path& input : inputs) {
    if (input.empty()) continue;
    if (std::filesystem::equivalent(output, input, ec))
      fail(option, " ", output.string(), " is the input ", input.string(),
           ": writing it would destroy the input; choose another output");
  }
}

}  // namespace floorcast::core
