#!/bin/bash
# SPDX-License-Identifier: MIT
# Scale benchmark (issue 17 step 5): the kit's robot history at TASKS tasks (10,000: 10.9M quads)
# bulk-loaded into a new store as `rkg load` does (rkg_storage_load_bench: unjournaled, then
# durable), and through the WAL by rkg_query_bench (BulkLoader, one transaction) under
# /usr/bin/time -v: load wall and CPU seconds, quads/s, peak RSS, bytes per quad; then the kit's
# selective queries (q01, q04, q05, q08, q10) at TASKS and at BASE tasks (1,000), medians of
# REPEAT runs in process, union default graph. Virtuoso's load of the same file: PEERS=virtuoso
# runs the kit's runner (run_all.sh, one trivial query) and prints its triples/s.
# Usage: bash tests/bench/storage/scale_bench.sh
#   env: BUILD=build, TASKS=10000, BASE=1000, REPEAT=5, DATA=/tmp/bench-data,
#        WORK=/tmp/rkg-scale-bench (store files), PEERS="" (or virtuoso)
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
kit="${RKG_BENCH_DIR:-$root/../shared/bench}"
BUILD="${BUILD:-$root/build}"
TASKS="${TASKS:-10000}"
BASE="${BASE:-1000}"
REPEAT="${REPEAT:-5}"
DATA="${DATA:-/tmp/bench-data}"
WORK="${WORK:-/tmp/rkg-scale-bench}"
PEERS="${PEERS:-}"
bench="$BUILD/query/eval/rkg_query_bench"
loader="$BUILD/tests/bench/storage/rkg_storage_load_bench"
if [ ! -x "$bench" ] || [ ! -x "$loader" ]; then
  cmake -S "$root" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD" --target rkg_query_bench rkg_storage_load_bench -j2 >/dev/null
fi
[ -x /usr/bin/time ] || { echo "needs /usr/bin/time (Debian package time)" >&2; exit 1; }
mkdir -p "$WORK"
q="$kit/queries"
selective=("$q/q01_latest_status_one_task.rq" "$q/q04_next_event_chain.rq" "$q/q05_time_window.rq"
  "$q/q08_ask_failure.rq" "$q/q10_selective_lookup.rq")
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
for tasks in "$BASE" "$TASKS"; do
  nq="$DATA/tasks-$tasks/history.nq"
  [ -f "$nq" ] || python3 "$kit/gen_history.py" --tasks "$tasks" --out "$DATA/tasks-$tasks" >&2
  db="$WORK/tasks-$tasks.db"
  # What `rkg load` does to a new store: unjournaled, one transaction, then durable.
  "$loader" "$WORK/unjournaled-$tasks.db" "$nq"
  rm -f "$WORK/unjournaled-$tasks.db"*
  if [ ! -f "$db" ]; then
    # Through the WAL, as a load into a live store goes (and the store the queries run on).
    rm -f "$db.part"*
    /usr/bin/time -v -o "$WORK/load-$tasks.time" "$bench" --db "$db.part" --load "$nq" --repeat 1 \
      "$q/q10_selective_lookup.rq" > /dev/null 2> "$WORK/load-$tasks.log"
    mv "$db.part" "$db"
    python3 - "$WORK/load-$tasks.time" "$db" "$DATA/tasks-$tasks/manifest.json" <<'PY'
import json, os, re, sys
t = open(sys.argv[1]).read()
get = lambda k: re.search(re.escape(k) + r": (.*)", t).group(1)
wall = get("Elapsed (wall clock) time (h:mm:ss or m:ss)").split(":")
wall = sum(float(x) * 60 ** i for i, x in enumerate(reversed(wall)))
cpu = float(get("User time (seconds)")) + float(get("System time (seconds)"))
quads = json.load(open(sys.argv[3]))["quads"]
size = os.path.getsize(sys.argv[2])
print(f"load {quads:,} quads: wall {wall:.1f} s ({quads / wall:,.0f} quads/s), CPU {cpu:.1f} s "
      f"({quads / cpu:,.0f} quads/CPU-s), peak RSS {int(get('Maximum resident set size (kbytes)')) / 1024:.0f} MiB, "
      f"file {size / 2**20:.0f} MiB = {size / quads:.1f} bytes/quad")
PY
  fi
  echo "== $tasks tasks"
  "$bench" --db "$db" --union --repeat "$REPEAT" --markdown "${selective[@]}"
done
if [ -n "$PEERS" ]; then
  qdir=$(mktemp -d)
  cp "$q/q10_selective_lookup.rq" "$qdir/"
  ENGINES="$PEERS" SCALES="$TASKS" WRITE_SECONDS=0 SKIP_GEN=1 DATA="$DATA" BENCH_QUERIES="$qdir" \
    REPEAT=1 RESULTS="$WORK/peers" bash "$kit/run_all.sh" > "$WORK/peers.log" 2>&1 || true
  for f in "$WORK"/peers/raw-*/*-"$TASKS".json; do
    [ -f "$f" ] && python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print(sys.argv[1].split('/')[-1], 'load', round(r['load']['triples_per_s']), 'triples/s')" "$f"
  done
fi
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
