# floorcast front end. The two set-up commands of the README are `make floors` and `make test`;
# both install missing Debian packages first (scripts/deps.sh).
BUILD      ?= build
ASAN_BUILD ?= build-asan
JOBS       ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure build test bench asan fuzz format floors demo clean package peer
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

# The Debian packages floorcast-runtime, floorcast-tools (and floorcast-tools-mpi when MPI was
# found) in $(DIST)/, lintian-checked
# (scripts/package.sh, docs/deployment.md#make-package). Builds only the four packaged programs.
package: configure
	cmake --build $(BUILD) -j $(JOBS) --target floorcast lidar-bridge map-tools raycast-gen
	scripts/package.sh --build $(BUILD) --out $(DIST) --lintian

# MRPT's pf-localization beside floorcast on the Intel log (scripts/peer-mrpt.sh,
# docs/performance.md "Against the peer"); mrpt-apps comes with `scripts/deps.sh mrpt-apps`.
peer: configure
	@scripts/deps.sh mrpt-apps
	cmake --build $(BUILD) -j $(JOBS) --target floorcast map-tools raycast-gen
	scripts/peer-mrpt.sh $(BUILD)

# Every Google Benchmark target lands in $(BUILD)/bench/; run them all, one after another.
bench: build
	@set -e; for b in $(BUILD)/bench/*; do [ -x "$$b" ] || continue; echo "== $$b"; "$$b" --benchmark_counters_tabular=true $(BENCH_ARGS); done

asan: deps
	cmake -S . -B $(ASAN_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=Debug -DFLOORCAST_SANITIZE=ON -DFLOORCAST_BENCHMARKS=OFF
	cmake --build $(ASAN_BUILD) -j $(JOBS)
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --test-dir $(ASAN_BUILD) --output-on-failure -j $(JOBS) --timeout 1200

# libFuzzer targets (clang, ASan + UBSan over the targets and every library they link), each run
# for FUZZ_SECONDS on a scratch copy of its committed corpus; new inputs stay in
# $(FUZZ_BUILD)/corpus. FUZZERS="a b" runs only those. A crash, leak, sanitizer report, input
# slower than FUZZ_TIMEOUT s or above FUZZ_RSS_MB stops with the input saved as
# $(FUZZ_BUILD)/artifacts/NAME-crash-* (or -leak-, -timeout-, -oom-): minimise it with
# `$(FUZZ_BUILD)/fuzz/NAME -minimize_crash=1 -runs=10000 FILE` and add it to the corpus folder,
# where `make test` replays it for good (docs/reliability.md). Every fuzzer runs even when one
# fails; the make fails at the end naming them. cmake/fuzz/{asan,lsan}.supp: libhdf5's own
# memory errors on corrupt files (documented there).
FUZZ_BUILD   ?= build-fuzz
FUZZ_SECONDS ?= 30
FUZZ_TIMEOUT ?= 10
FUZZ_RSS_MB  ?= 2048
FUZZERS      ?=
FUZZ_CCACHE  := $(if $(shell command -v ccache),-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fuzz:
	@scripts/deps.sh clang
	CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFLOORCAST_FUZZ=ON -DFLOORCAST_BENCHMARKS=OFF $(FUZZ_CCACHE)
	cmake --build $(FUZZ_BUILD) -j $(JOBS) --target fuzzers
	@mkdir -p $(FUZZ_BUILD)/artifacts; failed=; \
	export ASAN_OPTIONS=allocator_may_return_null=1:suppressions=$(CURDIR)/cmake/fuzz/asan.supp LSAN_OPTIONS=suppressions=$(CURDIR)/cmake/fuzz/lsan.supp; \
	while IFS='=' read -r name corpus; do [ -n "$$name" ] || continue; \
	  if [ -n "$(FUZZERS)" ]; then case " $(FUZZERS) " in *" $$name "*) ;; *) continue;; esac; fi; \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$name; cp -r "$$corpus"/. $(FUZZ_BUILD)/corpus/$$name/; \
	  echo "== $$name ($(FUZZ_SECONDS) s)"; \
	  (cd $(FUZZ_BUILD) && fuzz/$$name -max_total_time=$(FUZZ_SECONDS) -timeout=$(FUZZ_TIMEOUT) \
	    -rss_limit_mb=$(FUZZ_RSS_MB) -print_final_stats=1 -artifact_prefix=artifacts/$$name- \
	    corpus/$$name) || failed="$$failed $$name"; \
	done < $(FUZZ_BUILD)/fuzz/fuzzers.txt; \
	if [ -n "$$failed" ]; then echo "make fuzz: failed:$$failed (inputs in $(FUZZ_BUILD)/artifacts/)"; exit 1; fi

# The robot from module 0 to module 14 in the world simulator, scored against its truth
# (scripts/demo.sh, docs/running.md "make demo"): make demo [KIDNAP=1] [KIDNAP_AT=T:M:x,y,th]
# [TIME_SCALE=4] [PEOPLE=4].
demo: floors
	KIDNAP=$(KIDNAP) KIDNAP_AT=$(KIDNAP_AT) TIME_SCALE=$(TIME_SCALE) PEOPLE=$(PEOPLE) scripts/demo.sh $(BUILD)

format:
	git ls-files '*.cpp' '*.hpp' | xargs clang-format -i

clean:
	rm -rf $(BUILD) $(ASAN_BUILD)

# The main job: regenerate every module of data/building.yaml into build/floors/ (pipeline/floors.mk).
-include pipeline/floors.mk
