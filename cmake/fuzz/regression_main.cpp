// Replays a fuzz corpus through LLVMFuzzerTestOneInput without libFuzzer, so every committed
// seed and every crash ever found stays a regression test of `make test` (built with g++, no
// sanitizer runtime needed). A crash or an escaping exception fails the test; the input that
// did it is named first.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <algorithm>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

// Under `make asan` (ASan + LSan): a corpus file whose corrupt metadata makes libhdf5 ask
// malloc for 2^60 bytes must get NULL, as in a normal build (HDF5 then reports an error), and
// libhdf5's own leaks on such files are not ours (cmake/fuzz/asan.supp, lsan.supp explain both).
// The sanitizer runtimes call these when present; other builds never do.
extern "C" const char* __asan_default_options() { return "allocator_may_return_null=1"; }
extern "C" const char* __lsan_default_suppressions() { return "leak:libhdf5_serial.so\n"; }

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
    return 2;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(argv[1]))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::fprintf(stderr, "%s\n", f.c_str());
    std::ifstream in(f, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("%zu passed, 0 failed\n", files.size());
  return files.empty() ? 1 : 0;
}
