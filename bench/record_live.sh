#!/usr/bin/env bash
# The windowed target of issue 20: `objscan record` under Xvfb (Mesa's
# software OpenGL) replaying a scan at its recorded rate (30 Hz) in a loop,
# with the live view and live tracking on, recording for SECONDS from UI
# frame 30. Prints frames recorded and dropped, the UI's frames per second,
# resident memory every 30 s and the CPU share of each named thread, from
# the run's --report JSON (kept as OUT/report.json).
#
# usage: bench/record_live.sh [OBJSCAN] [SECONDS] [SCAN] [OUT]
#   OBJSCAN  the binary (build/apps/objscan/objscan)
#   SECONDS  how long to record (300)
#   SCAN     what to replay (../shared/data/7scenes-redkitchen: 500 real
#            Kinect v1 frames; it loops, so the camera jumps back at each
#            end and live tracking starts a new model there; a synthetic
#            orbit from `objscan synth` closes on itself and tracks through)
#   OUT      where the recordings and report go (a new temporary folder)
set -euo pipefail
OBJSCAN=${1:-build/apps/objscan/objscan}
SECONDS_TO_RECORD=${2:-300}
SCAN=${3:-../shared/data/7scenes-redkitchen}
OUT=${4:-$(mktemp -d /tmp/objscan-record-live.XXXXXX)}
mkdir -p "$OUT"
command -v xvfb-run >/dev/null || { echo "record_live.sh: needs xvfb-run (Debian package xvfb)" >&2; exit 1; }
printf '30 space\n31 wait\n32 quit\n' > "$OUT/script.txt"
echo "record_live.sh: recording ${SECONDS_TO_RECORD} s of replay:$SCAN into $OUT" >&2
xvfb-run -a -s '-screen 0 1280x1024x24' "$OBJSCAN" record --device "replay:$SCAN" --loop \
  --seconds "$SECONDS_TO_RECORD" --script "$OUT/script.txt" --report "$OUT/report.json" -o "$OUT/recordings"
python3 - "$OUT/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
rec = r["recorded"]
print(f"device {r['device']}: {r['elapsed_s']:.1f} s, {r['device_frames']} device frames read")
print(f"recorded {rec['frames']} frames, dropped {rec['dropped_device']} (device gaps) + {rec['dropped_queue']} (queue full)")
print(f"UI {r['ui_fps']:.1f} frames/s ({r['ui_frames']} frames)")
t = r["tracker"]
print(f"live tracker: {t['tracked']} tracked, {t['skipped']} skipped, {t['accepted']} accepted, {t['restarts']} new models, now {t['state']}")
print("resident memory: " + ", ".join(f"{s['t_s']:.0f} s {s['rss_mb']:.1f} MB" for s in r["samples"]) + f"; at the end {r['rss_mb']:.1f} MB")
print("CPU per thread (cores = CPU seconds / wall seconds):")
for th in r["threads"]:
    if th["cpu_s"] >= 0.05:
        print(f"  {th['name']:<16} x{th['threads']:<2} {th['cpu_s']:8.1f} s  {th['cores']:.3f} cores")
PY
