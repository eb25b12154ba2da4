# objscan front door: `make demo` and `make test` do the whole set-up
# (Debian packages, configure, build) on a fresh Debian 12 machine.
BUILD_DIR ?= build
BUILD_TYPE ?= RelWithDebInfo
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
DEMO_DIR ?= demo-output
FUZZ_SECONDS ?= 10
FUZZ_RUNS ?= 0

.PHONY: all deps configure build test test-sanitize test-sanitize-quick demo bench fuzz clean

all: build

deps:
	@./scripts/install-deps.sh

$(BUILD_DIR)/build.ninja: CMakeLists.txt | deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS)

configure: deps
	cmake -S . -B $(BUILD_DIR) -G Ninja -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS)

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

# The whole test suite built with AddressSanitizer + UBSan (build-sanitize/;
# the Python module and benchmarks left out): any report fails its test.
SANITIZE_DIR ?= build-sanitize
test-sanitize: deps
	cmake -S . -B $(SANITIZE_DIR) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOBJSCAN_SANITIZE=ON \
	  -DOBJSCAN_PYTHON_MODULE=OFF -DOBJSCAN_BUILD_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(SANITIZE_DIR) -j $(JOBS)
	cd $(SANITIZE_DIR) && ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
	  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ctest --output-on-failure -j $(JOBS) --timeout 3000

# The part of test-sanitize that fits CI: the unit tests of core, io and
# posegraph (the layers that read users' files) in the fuzz build (clang,
# ASan + UBSan; scripts/test_sanitize_quick.sh).
test-sanitize-quick: deps
	@JOBS=$(JOBS) ./scripts/test_sanitize_quick.sh

demo: build
	@./scripts/demo.sh $(BUILD_DIR)/apps/objscan/objscan $(DEMO_DIR)

bench: build
	@for b in $(BUILD_DIR)/bench/bench_*; do [ -x "$$b" ] && "$$b"; done

# libFuzzer targets of fuzz/, FUZZ_SECONDS each, or FUZZ_RUNS inputs each
# from a fixed seed (CI's short pass) (scripts/fuzz.sh; build-fuzz/).
fuzz: deps
	@FUZZ_RUNS=$(FUZZ_RUNS) ./scripts/fuzz.sh $(FUZZ_SECONDS)

clean:
	rm -rf $(BUILD_DIR) $(DEMO_DIR) build-fuzz $(SANITIZE_DIR)
