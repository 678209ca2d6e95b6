#!/bin/bash
# SPDX-License-Identifier: MIT
# rkg simulate runs a shipped scenario headless and reports its outcome as JSON; --record
# saves the camera frames; a missing scenario is an error, not a crash.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$RKG" simulate "$root/executor/control/scenarios/grasp_pen_parallel.json" --record "$work/frames" \
  > "$work/out.json"
python3 - "$work/out.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["success"] is True and r["held"] == "pen", r
assert r["ticks"] > 0 and r["virtual_seconds"] > 0, r
print("simulate ok:", r["virtual_seconds"], "virtual s,", len(r["steps"]), "steps")
PY
[ "$(ls "$work/frames" | grep -c '\.png$')" -gt 10 ]
if "$RKG" simulate "$work/none.json" 2> "$work/err"; then exit 1; fi
grep -q "rkg simulate:" "$work/err"
