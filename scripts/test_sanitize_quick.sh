#!/bin/bash
# make test-sanitize-quick: the part of `make test-sanitize` that fits CI.
# The unit tests of the layers that read users' files (core, io, posegraph)
# are built in the fuzz build (scripts/fuzz_build.sh: clang, ASan + UBSan),
# whose libraries `make fuzz` has already compiled, and run under ctest; any
# sanitizer report fails its test. Left out: the tests that run the objscan
# binary (CliInfo, CliRecordings), which the fuzz build does not link.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/fuzz_build.sh
tests=(core_test io_frames_test io_recordings_test io_files_test posegraph_test)
cmake --build "$build" --target "${tests[@]}"
labels="^($(IFS='|'; echo "${tests[*]}"))\$"
cd "$build"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --output-on-failure -j "${JOBS:-$(nproc)}" --timeout 1200 -L "$labels" -E '^(CliInfo|CliRecordings)\.'
