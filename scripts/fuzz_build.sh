#!/bin/bash
# Configures build-fuzz/ (or $FUZZ_BUILD_DIR): clang, every library compiled
# with libFuzzer's coverage, ASan and UBSan (-DOBJSCAN_FUZZ=ON), tests
# configured but built only on request. Sourced by scripts/fuzz.sh and
# scripts/test_sanitize_quick.sh, which share the build.
build=${FUZZ_BUILD_DIR:-build-fuzz}
command -v clang++ >/dev/null || { echo "fuzz: clang++ is not installed (scripts/install-deps.sh)"; exit 1; }
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DOBJSCAN_FUZZ=ON -DOBJSCAN_BUILD_TESTS=ON -DOBJSCAN_BUILD_BENCH=OFF -DOBJSCAN_PYTHON_MODULE=OFF >/dev/null
