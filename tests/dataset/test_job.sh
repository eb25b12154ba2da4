#!/bin/sh
# A stand-in for the reconstruction pipeline in the batch tests, until
# `objscan reconstruct` exists. Usage:
#   test_job.sh OBJSCAN SCAN OUT ID RUNS_LOG [SLEEP_S [FILL_KB]]
# It appends ID to RUNS_LOG (so tests can count how often a scan ran),
# writes FILL_KB kilobytes to OUT/payload.bin (to fill a disk: a write
# error exits 5), runs `objscan info --json SCAN` into OUT/info.json (a corrupt or empty
# scan makes it exit non-zero: status failed), and writes OUT/report.json:
# a scan with (almost) no valid depth is reported as tracking lost at frame 1,
# any other as success with its valid-depth fraction as a metric.
set -u
objscan=$1 scan=$2 out=$3 id=$4 runs=$5 sleep_s=${6:-0} fill_kb=${7:-0}
echo "$id" >> "$runs"
[ "$sleep_s" = 0 ] || sleep "$sleep_s"
if [ "$fill_kb" != 0 ]; then
  head -c "${fill_kb}K" /dev/zero > "$out/payload.bin" || exit 5
fi
"$objscan" info --json "$scan" > "$out/info.json" || exit $?
valid=$(sed -n 's/.*"valid_fraction": *\([0-9.eE+-]*\).*/\1/p' "$out/info.json" | head -n 1)
[ -n "$valid" ] || { echo "no valid_fraction in info.json" >&2; exit 3; }
if awk -v v="$valid" 'BEGIN { exit !(v < 0.05) }'; then
  printf '{"status": "lost", "lost_at": 1, "reason": "no valid depth to track", "metrics": {"valid_fraction": %s}}\n' "$valid" > "$out/report.json"
  exit 4
fi
printf '{"status": "success", "metrics": {"valid_fraction": %s}}\n' "$valid" > "$out/report.json"
