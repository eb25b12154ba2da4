#!/bin/sh
# A stand-in for `objscan inspect` in the batch tests. Usage:
#   test_inspect.sh OUT ID
# Writes OUT/inspection.json: ok1 and ok3 accepted, ok2 rejected with a
# reason, nodepth (lost) rejected, and for "broken" ids a file that is not JSON.
set -u
out=$1 id=$2
case "$id" in
  ok1|ok3) printf '{"verdict": "accept", "score": 0.8, "reasons": []}\n' > "$out/inspection.json" ;;
  ok2) printf '{"verdict": "reject", "score": 0.3, "reasons": ["doubled surfaces", "frames 3-9 disagree"]}\n' > "$out/inspection.json" ;;
  broken*) printf 'not json' > "$out/inspection.json" ;;
  *) printf '{"verdict": "reject", "score": 0.0, "reasons": ["tracking was lost"]}\n' > "$out/inspection.json" ;;
esac
