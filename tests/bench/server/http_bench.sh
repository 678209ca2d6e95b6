#!/bin/bash
# SPDX-License-Identifier: MIT
# rkgd under HTTP load next to Virtuoso, in one run: (a) one client posting durable 12-triple
# INSERT DATA transactions back to back, (b) 32 clients running the shared bench query mix for
# DURATION seconds while WRITERS clients post the same transactions. Prints a markdown table.
#
#   bash tests/bench/server/http_bench.sh            # DURATION=60 WRITE_SECONDS=10
#   DURATION=10 WRITE_SECONDS=5 ENGINES=rkg bash tests/bench/server/http_bench.sh
#
# Settings: DURATION (s, phase b), WRITE_SECONDS (s, phase a), READERS=32, WRITERS=1,
# ENGINES="rkg virtuoso", DATA=/tmp/bench-data/tasks-1000 (generated when missing),
# RKG_BUILD_DIR (default build/), RKG_BENCH_DIR (the shared kit, default ../shared/bench),
# PORT=17990, OUT=/tmp/rkg-http-bench (JSON of every phase, logs, the table as report.md),
# RKGD_ARGS (more rkgd flags, e.g. "--synchronous-full"), RKG_LOAD_ARGS (more `rkg load`
# flags, e.g. "--page-size 4096"; the loaded store is kept in OUT and reused).
# rkgd gets a 600 s query deadline, as the kit gives Virtuoso (MaxQueryExecutionTime=600).
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
kit="${RKG_BENCH_DIR:-$root/../shared/bench}"
build="${RKG_BUILD_DIR:-$root/build}"
DURATION="${DURATION:-60}" WRITE_SECONDS="${WRITE_SECONDS:-10}"
READERS="${READERS:-32}" WRITERS="${WRITERS:-1}"
ENGINES="${ENGINES:-rkg virtuoso}"
DATA="${DATA:-/tmp/bench-data/tasks-1000}"
PORT="${PORT:-17990}"
OUT="${OUT:-/tmp/rkg-http-bench}"
queries="${BENCH_QUERIES:-$kit/queries}"
load="$build/tests/bench/server/rkg_http_load"
for f in "$build/server/rkgd" "$build/server/rkg" "$load"; do
  [ -x "$f" ] || { echo "missing $f: build rkgd rkg rkg_http_load first" >&2; exit 1; }
done
mkdir -p "$OUT"
if [ ! -f "$DATA/manifest.json" ]; then
  tasks=$(basename "$DATA" | sed 's/^tasks-//')
  python3 "$kit/gen_history.py" --tasks "$tasks" --out "$DATA"
fi
tag="hb$(date +%s)"

# commits_total of rkgd's /metrics (empty for engines without it)
commits() {
  [ -n "$1" ] || return 0
  python3 -c 'import sys, urllib.request
for l in urllib.request.urlopen(sys.argv[1] + "/metrics", timeout=10).read().decode().splitlines():
    if l.startswith("rkg_commits_total "): print(l.split()[1])' "$1" 2>/dev/null || true
}
# up URL: true once URL answers 200
up() { python3 -c 'import sys, urllib.request; urllib.request.urlopen(sys.argv[1], timeout=2)' "$1" 2>/dev/null; }

# run_phases NAME URL METRICS_BASE: writes $OUT/NAME-{alone,mixed}.json
run_phases() {
  local name=$1 url=$2 base=$3 c0 c1
  echo "== $name: one writer alone, ${WRITE_SECONDS}s" >&2
  "$load" --url "$url" --writers 1 --seconds "$WRITE_SECONDS" --tag "${tag}a_$name" --check \
    > "$OUT/$name-alone.json"
  echo "== $name: $READERS readers (query mix) + $WRITERS writer(s), ${DURATION}s" >&2
  c0=$(commits "$base")
  "$load" --url "$url" --writers "$WRITERS" --readers "$READERS" --queries "$queries" \
    --seconds "$DURATION" --tag "${tag}m_$name" --check > "$OUT/$name-mixed.json"
  c1=$(commits "$base")
  if [ -n "$c0" ] && [ -n "$c1" ]; then
    echo "$c0 $c1" > "$OUT/$name-commits.txt"
  else
    rm -f "$OUT/$name-commits.txt"
  fi
}

pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
}
trap cleanup EXIT

for engine in $ENGINES; do
  case $engine in
    rkg)
      db="$OUT/rkg-$(basename "$DATA").db"
      if [ ! -f "$db.base" ]; then
        rm -f "$db.base"*
        # shellcheck disable=SC2086
        "$build/server/rkg" load --quiet --db "$db.base" ${RKG_LOAD_ARGS:-} "$DATA/history.nq"
      fi
      rm -f "$db" "$db-wal" "$db-shm"
      cp "$db.base" "$db"
      "$build/server/rkgd" --db "$db" --port "$PORT" --union-default-graph --log-level warn \
        --threads $((READERS + WRITERS + 16)) --max-concurrent-queries $((READERS + 8)) \
        --query-timeout-ms 600000 ${RKGD_ARGS:-} \
        > "$OUT/rkgd.log" 2>&1 &
      rpid=$!
      pids+=("$rpid")
      for _ in $(seq 100); do
        up "http://127.0.0.1:$PORT/health" && break
        sleep 0.2
      done
      run_phases rkg "http://127.0.0.1:$PORT/sparql" "http://127.0.0.1:$PORT"
      kill -TERM "$rpid"
      wait "$rpid" || true
      ;;
    virtuoso)
      coproc VIRT { exec /usr/bin/python3 "$root/tests/bench/server/virtuoso_up.py" --kit "$kit" \
        --data "$DATA" --http-threads $((READERS + WRITERS + 8)) 2>"$OUT/virtuoso_up.log"; }
      vpid=$VIRT_PID
      pids+=("$vpid")
      vurl=""
      while read -r word url _ <&"${VIRT[0]}"; do
        if [ "$word" = READY ]; then vurl=$url; break; fi
      done
      [ -n "$vurl" ] || { echo "virtuoso did not start; see $OUT/virtuoso_up.log" >&2; exit 1; }
      run_phases virtuoso "$vurl" ""
      eval "exec ${VIRT[1]}>&-"
      wait "$vpid" || true
      ;;
    *) echo "unknown engine $engine" >&2; exit 2 ;;
  esac
done

python3 - "$OUT" "$DURATION" "$READERS" "$WRITERS" $ENGINES <<'PY' | tee "$OUT/report.md"
import json, os, sys
out, duration, readers, writers, engines = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5:]
def load(p):
    try:
        return json.load(open(p))
    except OSError:
        return None
print("| engine | phase | write tx/s | write p50 / p99 ms | commits/s | queries/s | query p50 / p99 ms | errors | missing triples |")
print("|---|---|---|---|---|---|---|---|---|")
for e in engines:
    for phase, label in (("alone", "1 writer alone"), ("mixed", "%s readers + %s writer(s), %s s" % (readers, writers, duration))):
        j = load(os.path.join(out, "%s-%s.json" % (e, phase)))
        if not j:
            continue
        w, q = j.get("write", {}), j.get("query")
        commits = "n/a"
        cp = os.path.join(out, "%s-commits.txt" % e)
        if phase == "mixed" and os.path.exists(cp):
            c0, c1 = map(float, open(cp).read().split())
            commits = "%.1f" % ((c1 - c0) / j["seconds"])
        errors = w.get("errors", 0) + (q or {}).get("errors", 0)
        print("| %s | %s | %.1f | %.2f / %.2f | %s | %s | %s | %d | %s |" % (
            e, label, w.get("per_s", 0), w.get("p50_ms", 0), w.get("p99_ms", 0), commits,
            "%.1f" % q["per_s"] if q else "-",
            "%.2f / %.2f" % (q["p50_ms"], q["p99_ms"]) if q else "-",
            errors, j.get("missing_triples", "?")))
print()
for e in engines:
    j = load(os.path.join(out, "%s-mixed.json" % e))
    if j and j.get("per_query"):
        print("%s, per query under load (n, p50 ms, p99 ms): %s" % (e, ", ".join(
            "%s %d/%.1f/%.1f" % (k.split("_")[0], v["n"], v["p50_ms"], v["p99_ms"]) for k, v in sorted(j["per_query"].items()))))
for e in engines:
    for phase in ("alone", "mixed"):
        j = load(os.path.join(out, "%s-%s.json" % (e, phase)))
        for side in ("write", "query"):
            if j and j.get(side, {}).get("first_error"):
                print("%s %s first %s error: %s" % (e, phase, side, j[side]["first_error"][:200]))
print()
print("load average: %s" % open("/proc/loadavg").read().strip())
PY
