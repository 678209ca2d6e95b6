#!/bin/bash
# SPDX-License-Identifier: MIT
# Bulk-load benchmark: `rkg load` of the N-Quads robot history next to Virtuoso's and
# Oxigraph's loads of the same file, measured in the same run with ../shared/bench.
# Usage: bash tests/bench/load_bench.sh   (TASKS=1000 RUNS=3 PEER_PASSES=1 PEERS="virtuoso oxigraph")
# Prints a table of triples/s and peak RSS; writes it to $RESULTS/load-<date>.md.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
kit="${RKG_BENCH_DIR:-$root/../shared/bench}"
TASKS="${TASKS:-1000}"
RUNS="${RUNS:-3}"
PEER_PASSES="${PEER_PASSES:-1}"
PEERS="${PEERS:-virtuoso oxigraph}"
DATA="${DATA:-/tmp/bench-data}"
RESULTS="${RESULTS:-/tmp/rkg-bench-results}"
RKG="${RKG:-$root/build/server/rkg}"
date="$(date +%Y-%m-%d)"
mkdir -p "$RESULTS"
[ -x "$RKG" ] || { echo "build rkg first (bash deploy/build.sh)" >&2; exit 1; }
[ -x /usr/bin/time ] || { apt-get update -qq && apt-get install -y -qq time; }
nq="$DATA/tasks-$TASKS/history.nq"
[ -f "$nq" ] || python3 "$kit/gen_history.py" --tasks "$TASKS" --out "$DATA/tasks-$TASKS"
quads=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['quads'])" "$DATA/tasks-$TASKS/manifest.json")

ours=()
run_ours() {
  local db="/tmp/rkg-load-bench-$$.db"
  rm -f "$db"*
  /usr/bin/time -f "%e %M" -o "$RESULTS/ours.time" "$RKG" load --quiet --db "$db" "$nq" 2>/dev/null
  ours+=("$(cat "$RESULTS/ours.time")")
  "$RKG" stats --db "$db" | awk '$1=="quads"{print "rkg: " $2 " quads in store"}'
  rm -f "$db"*
}

echo "load avg before: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((i = 0; i < RUNS; i++)); do run_ours; done
# The peers' loads, through the kit's own runners (one trivial query, no write phase).
qdir=$(mktemp -d)
cp "$kit/queries/q10_selective_lookup.rq" "$qdir/"
rm -rf "$RESULTS/peers"
ENGINES="$PEERS" SCALES="$TASKS" WRITE_SECONDS=0 SKIP_GEN=1 DATA="$DATA" BENCH_QUERIES="$qdir" \
  REPEAT="$PEER_PASSES" \
  RESULTS="$RESULTS/peers" bash "$kit/run_all.sh" > "$RESULTS/peers.log" 2>&1 || true
for ((i = 0; i < RUNS; i++)); do run_ours; done
echo "load avg after: $(cut -d' ' -f1-3 /proc/loadavg)"

python3 - "$quads" "$RESULTS/peers" "$TASKS" "$RESULTS/load-$date.md" "${ours[@]}" <<'PY'
import json, os, re, statistics, sys
quads, raw, tasks, out = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4]
runs = [tuple(map(float, r.split())) for r in sys.argv[5:]]
secs = statistics.median(r[0] for r in runs)
rows = [("rkg", quads / secs, max(r[1] for r in runs) / 1024, f"median of {len(runs)}")]
import glob
for engine in ("virtuoso", "oxigraph"):
    found = sorted(glob.glob(os.path.join(raw, "raw-*", f"{engine}-{tasks}.json")))
    if not found:
        continue
    rates, peaks = [], []
    for p in found:
        res = json.load(open(p))
        rates.append(res["load"]["triples_per_s"])
        rss = res.get("rss", {})
        peak = rss.get("time_v_max_rss_kb") or rss.get("hwm_kb")
        tf = p[:-5] + ".time"
        if os.path.exists(tf):
            m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(tf).read())
            peak = int(m.group(1)) if m else peak
        if peak:
            peaks.append(peak / 1024)
    rows.append((engine, statistics.median(rates), max(peaks) if peaks else None,
                 f"median of {len(rates)} (kit runner)"))
best_peer = max((r[1] for r in rows[1:]), default=None)
lines = [f"| engine | triples/s | ratio to rkg | peak RSS MiB | note |", "|---|---:|---:|---:|---|"]
for name, tps, peak, note in rows:
    ratio = tps / rows[0][1]
    lines.append(f"| {name} | {tps:,.0f} | {ratio:.2f} | {peak:.0f} | {note} |" if peak else
                 f"| {name} | {tps:,.0f} | {ratio:.2f} | – | {note} |")
if best_peer:
    lines.append(f"\nrkg / fastest peer: {rows[0][1] / best_peer:.2f}x (target >= 1.0, stretch 1.5)")
text = f"Bulk load of {quads:,} quads ({tasks} tasks)\n\n" + "\n".join(lines) + "\n"
open(out, "w").write(text)
print(text)
PY
