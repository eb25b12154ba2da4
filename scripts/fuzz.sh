#!/bin/bash
# make fuzz: builds the libFuzzer targets of fuzz/ with clang (ASan + UBSan,
# in build-fuzz/) and runs each for FUZZ_SECONDS on a copy of its seed
# corpus (tests/fuzz/<target>/; what it finds stays in
# build-fuzz/corpus/<target>/). A crash, a sanitizer report, a leak, an
# uncaught exception that is not one of objscan's typed errors, a hang of
# more than 10 s or 2 GB of memory stop the run: the input is written to
# build-fuzz/crashes/ and the script fails. Usage:
#   scripts/fuzz.sh [SECONDS [TARGET...]]     (default 10 s, every target)
# With FUZZ_RUNS=N (CI's short pass) each target instead runs N inputs from
# a fixed seed on a fresh copy of its seed corpus (the mutations can still
# vary a little where threaded code changes the coverage feedback).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-10}
shift || true
source scripts/fuzz_build.sh
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=($(ls fuzz/fuzz_*.cpp | sed 's#fuzz/fuzz_##; s#\.cpp##'))
fi
cmake --build "$build" --target "${targets[@]/#/fuzz_}"
mkdir -p "$build/crashes"
failed=()
runs_limit=${FUZZ_RUNS:-0}
if [ "$runs_limit" -gt 0 ]; then budget=(-runs="$runs_limit" -seed=1); else budget=(-max_total_time="$seconds"); fi
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  [ "$runs_limit" -gt 0 ] && corpus="$build/corpus-runs/$t" && rm -rf "$corpus"
  mkdir -p "$corpus"
  cp -n tests/fuzz/"$t"/* "$corpus"/ 2>/dev/null || true
  log="$build/fuzz_$t.log"
  start=$(date +%s)
  if "$build/fuzz/fuzz_$t" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$build/crashes/$t-" "$corpus" >"$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    echo "fuzz_$t: ok, $runs executions in $(( $(date +%s) - start )) s, corpus $(ls "$corpus" | wc -l) inputs"
  else
    echo "fuzz_$t: FAILED (see $log; input in $build/crashes/)"
    grep -E "^==[0-9]+==ERROR|SUMMARY|uncaught|deadly signal" "$log" | head -5 || true
    failed+=("$t")
  fi
done
[ ${#failed[@]} -eq 0 ] || { echo "fuzz: ${#failed[@]} target(s) failed: ${failed[*]}"; exit 1; }
