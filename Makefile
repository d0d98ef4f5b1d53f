# floorcast front end. The two set-up commands of the README are `make floors` and `make test`;
# both install missing Debian packages first (scripts/deps.sh).
BUILD      ?= build
ASAN_BUILD ?= build-asan
JOBS       ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure build test bench asan fuzz format floors demo clean package
all: build

deps:
	@scripts/deps.sh

$(BUILD)/build.ninja: CMakeLists.txt | deps
	cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Release $(CMAKE_FLAGS)

configure: deps $(BUILD)/build.ninja

build: configure
	cmake --build $(BUILD) -j $(JOBS)

test: build
	ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS) --timeout 600

# The Debian packages floorcast-runtime and floorcast-tools in $(DIST)/, lintian-checked
# (scripts/package.sh, docs/deployment.md#make-package). Builds only the four packaged programs.
package: configure
	cmake --build $(BUILD) -j $(JOBS) --target floorcast lidar-bridge map-tools raycast-gen
	scripts/package.sh --build $(BUILD) --out $(DIST) --lintian

# Every Google Benchmark target lands in $(BUILD)/bench/; run them all, one after another.
bench: build
	@set -e; for b in $(BUILD)/bench/*; do [ -x "$$b" ] || continue; echo "== $$b"; "$$b" --benchmark_counters_tabular=true $(BENCH_ARGS); done

asan: deps
	cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Debug -DFLOORCAST_SANITIZE=ON -DFLOORCAST_BENCHMARKS=OFF
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS) --timeout 1200

# libFuzzer targets (clang, ASan + UBSan), each run for FUZZ_SECONDS on a scratch copy of its
# committed corpus; new inputs stay in $(FUZZ_BUILD)/corpus. A crash stops with the input saved
# as $(FUZZ_BUILD)/crash-*: add it to the corpus folder, where `make test` replays it for good.
FUZZ_BUILD   ?= build-fuzz
FUZZ_SECONDS ?= 30
fuzz:
	@scripts/deps.sh clang
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLOORCAST_FUZZ=ON -DFLOORCAST_BENCHMARKS=OFF
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzzers
	@set -e; while IFS='=' read -r name corpus; do [ -n "$$name" ] || continue; \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$name; cp -r "$$corpus"/. $(FUZZ_BUILD)/corpus/$$name/; \
	  echo "== $$name ($(FUZZ_SECONDS) s)"; \
	  (cd $(FUZZ_BUILD) && fuzz/$$name -max_total_time=$(FUZZ_SECONDS) -print_final_stats=1 corpus/$$name); \
	done < $(FUZZ_BUILD)/fuzz/fuzzers.txt

# The robot from module 0 to module 14 in the world simulator, scored against its truth
# (scripts/demo.sh, docs/running.md "make demo"): make demo [KIDNAP=1] [TIME_SCALE=4] [PEOPLE=4].
demo: floors
	KIDNAP=$(KIDNAP) TIME_SCALE=$(TIME_SCALE) PEOPLE=$(PEOPLE) scripts/demo.sh $(BUILD)

format:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)

# The main job: regenerate every module of data/building.yaml into build/floors/ (pipeline/floors.mk).
-include pipeline/floors.mk
