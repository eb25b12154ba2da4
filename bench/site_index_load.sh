#!/bin/bash
# How long a dataset site's index takes to load in a browser from disk: the
# site of the 10,933-scan Redwood metadata (../shared/data/redwood-3dscan),
# loaded in headless Chromium by a page that times an <iframe>'s load
# (navigation start to the end of its load event, styles included), three
# runs, each a fresh browser. Usage: bench/site_index_load.sh OBJSCAN [WORK_DIR]
set -euo pipefail
objscan=$1
work=${2:-$(mktemp -d)}
meta=$(dirname "$0")/../../shared/data/redwood-3dscan
[ -f "$meta/rgbds.json" ] || { echo "$meta is absent"; exit 77; }
rm -rf "$work/ds" "$work/site"
"$objscan" dataset init "$work/ds" >/dev/null
"$objscan" dataset import-redwood "$meta" -d "$work/ds" >/dev/null
/usr/bin/time -f "dataset site: %e s wall, %M KB peak" "$objscan" dataset site -d "$work/ds" -o "$work/site"
# A static <iframe> holds back the page's load event until it has loaded; its own navigation
# timing then says how long it took (request to the end of its load event).
cat >"$work/measure.html" <<HTML
<!DOCTYPE html><html><body><pre id="out"></pre>
<iframe id="f" src="file://$work/site/index.html" width="1200" height="900"></iframe>
<script>
window.addEventListener('load', function () {
  var w = document.getElementById('f').contentWindow;
  var t = w.performance.getEntriesByType('navigation')[0];
  document.getElementById('out').textContent = 'index load ' + t.loadEventEnd.toFixed(0) + ' ms (DOM ready ' +
      t.domContentLoadedEventEnd.toFixed(0) + ' ms), ' + w.document.querySelectorAll('a.category').length + ' categories';
});
</script></body></html>
HTML
for run in 1 2 3; do
  timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --allow-file-access-from-files --user-data-dir="$work/profile-$run" \
    --dump-dom "file://$work/measure.html" 2>/dev/null | grep -o '<pre id="out">[^<]*' | sed 's/<pre id="out">//'
done
