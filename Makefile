# AirHunt top-level entry points. `make demo` and `make test` work on a fresh Debian machine:
# each installs what is missing (scripts/install-deps, apt-get only), builds, and runs.
#   make demo    build and run the main job
#   make test    build and run every test: unit tests under ASan+UBSan, integration and
#                concurrency tests in Release, concurrency tests again under TSan
#   make bench   build and run the benchmarks (SOP table over data/sop, micro-benchmarks)
#   make build   configure and build (Release, warnings as errors)
#   make fuzz    build the libFuzzer targets with clang and run each FUZZ_SECONDS (fuzz/README.md)
#   make ros-demo  the ROS 1 node and the simulator bridge on a small world (README "Running the ROS node")
JOBS ?= $(shell nproc)
MAKEFLAGS += --no-print-directory
BUILD_DIR ?= build
ASAN_DIR ?= build-asan
TSAN_DIR ?= build-tsan
FUZZ_DIR ?= build-fuzz
FUZZ_SECONDS ?= 60
CMAKE_FLAGS ?=
# Ninja (scripts/install-deps) when present: unlike the Makefile generator it starts a library's
# compiles before the libraries it depends on are linked, so both CI cores stay busy at module
# boundaries. Only for a fresh build dir: an existing one keeps the generator it was made with.
GENERATOR ?= $(if $(shell command -v ninja 2>/dev/null),Ninja)
gen = $(if $(GENERATOR),$(if $(wildcard $(1)/CMakeCache.txt),,-G "$(GENERATOR)"))

.PHONY: all deps build demo ros-demo test test-fast test-release test-asan test-tsan bench fuzz clean

all: build

deps:
	@scripts/install-deps

build: deps
	@cmake -S . -B $(BUILD_DIR) $(call gen,$(BUILD_DIR)) -DCMAKE_BUILD_TYPE=Release -DAIRHUNT_WERROR=ON $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD_DIR) -j $(JOBS)

demo: build
	$(BUILD_DIR)/bin/airhunt demo

# ROS master on a free port, bridge + node, one quick-suite episode over ROS topics, a rosbag, and
# the result JSON of `airhunt run --json` (scripts/ros-demo; ROS_DEMO_FLAGS e.g. --rate 1).
ROS_DEMO_FLAGS ?=
ros-demo: build
	scripts/ros-demo --build-dir $(BUILD_DIR) $(ROS_DEMO_FLAGS)

test-fast: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) --timeout 600

# Unit tests under AddressSanitizer + UndefinedBehaviorSanitizer. -Og -g1 (line tables only) halves
# the compile time of -O1 -g (measured per file: 25 s -> 11 s for trajectory_optimizer.cpp) and
# keeps file:line in every sanitizer report; compiling is most of what a clean CI run spends.
SAN_FLAGS ?= -Og -g1
test-asan: deps
	@cmake -S . -B $(ASAN_DIR) $(call gen,$(ASAN_DIR)) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="$(SAN_FLAGS)" -DAIRHUNT_WERROR=ON \
	  -DAIRHUNT_SANITIZE=address,undefined -DAIRHUNT_BUILD_BENCHMARKS=OFF $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(ASAN_DIR) -j $(JOBS) --target tests_unit
	cd $(ASAN_DIR) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
	  ctest --output-on-failure -j $(JOBS) -L unit --timeout 900

# Concurrency tests under ThreadSanitizer (runs once tests labelled `concurrency` exist).
test-tsan: deps
	@cmake -S . -B $(TSAN_DIR) $(call gen,$(TSAN_DIR)) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="$(SAN_FLAGS)" -DAIRHUNT_WERROR=ON \
	  -DAIRHUNT_SANITIZE=thread -DAIRHUNT_BUILD_BENCHMARKS=OFF $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(TSAN_DIR) -j $(JOBS) --target tests_concurrency
	cd $(TSAN_DIR) && TSAN_OPTIONS=halt_on_error=1 ctest --output-on-failure -j $(JOBS) -L concurrency \
	  --no-tests=ignore --timeout 900

# What `make test` (and CI) runs: every test once, with the least compiling. Unit tests run under
# ASan+UBSan only (test-asan); the Release build compiles the binary, the benchmarks and the
# integration and concurrency tests and runs those; concurrency tests run again under TSan.
# Compiling the ~100 unit-test files a second time at -O3 would only add a run of the same tests
# without sanitizers. `make test-fast` still builds and runs everything in Release (the edit loop).
test-release: deps
	@cmake -S . -B $(BUILD_DIR) $(call gen,$(BUILD_DIR)) -DCMAKE_BUILD_TYPE=Release -DAIRHUNT_WERROR=ON $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD_DIR) -j $(JOBS) --target airhunt benchmarks tests_integration tests_concurrency
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS) -L 'integration|concurrency' --timeout 600

test: test-release test-asan test-tsan

# libFuzzer targets (fuzz/): clang with -fsanitize=fuzzer,address,undefined, each target run
# FUZZ_SECONDS seconds from its seed corpus (a working copy in FUZZ_DIR/corpus; the seeds in the
# repository are not changed). Prints executions and findings per target; exits 1 on a finding.
fuzz: deps
	@cmake -S . -B $(FUZZ_DIR) $(call gen,$(FUZZ_DIR)) -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_COMPILER=clang++ \
	  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DAIRHUNT_FUZZ=ON -DAIRHUNT_SANITIZE=address,undefined \
	  -DAIRHUNT_BUILD_TESTS=OFF -DAIRHUNT_BUILD_BENCHMARKS=OFF -DAIRHUNT_PCH=OFF $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(FUZZ_DIR) -j $(JOBS) --target fuzzers
	scripts/run-fuzzers $(FUZZ_DIR) $(FUZZ_SECONDS)

bench: build
	$(BUILD_DIR)/bin/airhunt sop bench data/sop --time-limit 1 --large-time-limit 10
	@for b in $(BUILD_DIR)/benchmarks/*/bench_*; do [ -x "$$b" ] && "$$b" --benchmark_min_time=0.2 || true; done

clean:
	rm -rf $(BUILD_DIR) $(ASAN_DIR) $(TSAN_DIR) $(FUZZ_DIR)
