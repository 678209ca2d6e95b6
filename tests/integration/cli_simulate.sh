#!/bin/bash
# SPDX-License-Identifier: MIT
# rkg simulate runs a shipped scenario as a task through the executor and a store and reports
# its outcome as JSON; --record saves the camera frames; with --db the task's history stays
# queryable (tick events, constraint events, final state); a missing scenario is an error.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$RKG" simulate "$root/executor/control/scenarios/grasp_pen_parallel.json" --record "$work/frames" \
  > "$work/out.json"
python3 - "$work/out.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["success"] is True and r["held"] == "pen" and r["state"] == "Succeeded", r
assert r["ticks"] > 0 and r["virtual_seconds"] > 0 and r["sim_steps"] > 1000, r
assert r["history_quads"] > 0 and r["constraint_events"] > 0, r
assert r["task"].startswith("https://w3id.org/rkg/kgr#sim_"), r
assert [s["status"] for s in r["steps"]] == ["success"] * 5, r["steps"]
print("simulate ok:", r["virtual_seconds"], "virtual s,", r["ticks"], "ticks,", len(r["steps"]), "steps")
PY
[ "$(ls "$work/frames" | grep -c '\.png$')" -gt 10 ]

# With --db: the history is in the store for rkg query.
"$RKG" simulate "$root/executor/control/scenarios/grasp_can_sequence.json" --db "$work/sim.db" \
  --id can1 > "$work/can.json"
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert r['success'] and r['task_id']=='can1', r" "$work/can.json"
q() { "$RKG" query --db "$work/sim.db" --format csv "$1" | tail -n +2 | tr -d "\r"; }
kgs='https://w3id.org/rkg/kgs#'
hist='https://w3id.org/rkg/graph/history/can1'
ticks=$(q "SELECT (COUNT(?e) AS ?n) WHERE { GRAPH <$hist> { ?e <${kgs}tickIndex> ?i } }")
[ "$ticks" -gt 10 ] || { echo "tick events: $ticks"; exit 1; }
classes=$(q "SELECT (COUNT(DISTINCT ?e) AS ?n) WHERE { GRAPH <$hist> { ?e a ?c FILTER(?c IN (<${kgs}P2PConstraintEvent>, <${kgs}P2LConstraintEvent>)) } }")
[ "$classes" -gt 0 ] || { echo "constraint events: $classes"; exit 1; }
state=$(q "SELECT ?s WHERE { GRAPH <https://w3id.org/rkg/graph/task/can1> { <https://w3id.org/rkg/kgr#can1> <${kgs}hasTaskState> ?s } }")
[ "$state" = "${kgs}Succeeded" ] || { echo "state: $state"; exit 1; }
kb=$(q "ASK { GRAPH <https://w3id.org/rkg/graph/kb/can1> { ?s ?p ?o } }")
[ "$kb" = "true" ] || { echo "no experience in the knowledge base: $kb"; exit 1; }
echo "history ok: $ticks tick events, $classes constraint events, $state"

if "$RKG" simulate "$work/none.json" 2> "$work/err"; then exit 1; fi
grep -q "rkg simulate:" "$work/err"
