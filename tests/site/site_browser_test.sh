#!/bin/bash
# The dataset site in a real browser: two synthetic scans reconstructed and
# inspected by `dataset batch`, `dataset site`, then headless Chromium loads
# the index, a category page and a scan page (DOM dumped after the scripts
# ran) and takes screenshots; check_site.py checks the DOM (counts, links
# that resolve, the viewer ready with the mesh's vertices, no script or
# console errors) and that the viewer's screenshot shows a rendered mesh.
# Usage: site_browser_test.sh OBJSCAN SOURCE_DIR WORK_DIR. Exit 77 (skip)
# without chromium or libjs-three, unless CI=true.
set -euo pipefail
objscan=$1
src=$2
work=$3

skip() {
  if [ "${CI:-}" = true ]; then echo "FAIL: $1"; exit 1; fi
  echo "SKIP: $1"
  exit 77
}
command -v chromium >/dev/null || skip "chromium is not installed (scripts/install-deps.sh)"
[ -f /usr/share/javascript/three/three.min.js ] || skip "libjs-three is not installed (scripts/install-deps.sh)"

rm -rf "$work"
mkdir -p "$work"
cd "$work"
"$objscan" synth --frames 60 --speed 0.3 --width 320 --height 240 --seed 2 -o a.zip >/dev/null
"$objscan" synth --frames 60 --speed 0.3 --width 320 --height 240 --seed 3 --scene textureless -o b.zip >/dev/null
"$objscan" dataset init ds >/dev/null
"$objscan" dataset add a.zip b.zip -d ds --category "potted plant" --create-category >/dev/null
"$objscan" dataset batch -d ds -j 2 -q
"$objscan" dataset report -d ds --format csv > table1.csv
"$objscan" dataset site -d ds -o site

browser() {  # NAME ARGS...: one headless Chromium run with a fresh profile, its log in NAME.log
  local name=$1
  shift
  timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --enable-unsafe-swiftshader --use-angle=swiftshader --enable-logging=stderr --v=0 \
    --user-data-dir="$work/profile-$name" "$@" 2>"$work/$name.log"
}
category=$(ls site/categories | grep potted)
browser index --virtual-time-budget=3000 --dump-dom "file://$work/site/index.html" >index.dom
browser category --virtual-time-budget=3000 --dump-dom "file://$work/site/categories/$category" >category.dom
browser scan --virtual-time-budget=20000 --dump-dom "file://$work/site/scans/a.html" >scan.dom
browser index-shot --virtual-time-budget=3000 --window-size=1200,1100 --screenshot="$work/index.png" \
  "file://$work/site/index.html" >/dev/null
browser scan-shot --virtual-time-budget=20000 --window-size=1100,1500 --screenshot="$work/scan.png" \
  "file://$work/site/scans/a.html" >/dev/null
/usr/bin/python3 "$src/check_site.py" "$work"
echo "site_browser: ok"
