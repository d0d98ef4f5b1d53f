// Writes the seeds of the artifact fuzzers (seed_artifacts.hpp) into the committed corpora:
// artifact_fuzz_seeds pipeline/artifacts/fuzz/corpus
#include <cstdio>

#include "floorcast/core/error.hpp"
#include "seed_artifacts.hpp"

int main(int argc, char** argv) try {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
    return 2;
  }
  floorcast::fuzz::write_seed_artifacts(argv[1]);
  return 0;
} catch (const floorcast::core::Error& e) {
  std::fprintf(stderr, "artifact_fuzz_seeds: %s\n", e.what());
  return 1;
}
