#!/bin/bash
# SPDX-License-Identifier: MIT
# The query mix (issue 17 point 2): the kit's 12 queries plus the 42 of mix/ (every SPARQL
# feature class), run over HTTP against rkgd and the HTTP peers (Virtuoso, oxigraph_http), with
# in-process Oxigraph for reference, through the peer kit's runners (RKG_BENCH_DIR, default
# ../shared/bench beside the repository). Then mix_report.py prints, per scale, every query's
# median per engine, rkg's ratio to the fastest HTTP peer, whether its rows agree with the
# peers' (multisets; in order where the outermost ORDER BY fixes it) and the geometric means.
# Usage: bash tests/bench/query/mix_bench.sh
#   env: SCALES="1000 10000"  ENGINES="virtuoso oxigraph_http oxigraph ours"
#        RKG_BUILD_DIR=build (with server/rkgd and server/rkg)  RKG_BENCH_PORT=7878
#        DATA=/tmp/bench-data  RESULTS=/tmp/rkg-query-mix  RUN_TIMEOUT=3600  ONLY="m17 q01"
# oxigraph_http answers some NOT EXISTS queries of the mix in more than the kit's 600 s a
# request (m17 at 1k tasks): drop it from ENGINES for a run that has to end within minutes.
#        REPORT_ONLY=1 (print the report of the last run again)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
kit="${RKG_BENCH_DIR:-$root/../shared/bench}"
[ -f "$kit/run_all.sh" ] || { echo "no peer kit at $kit (set RKG_BENCH_DIR)" >&2; exit 1; }
build="${RKG_BUILD_DIR:-$root/build}"
export SCALES="${SCALES:-1000 10000}"
export ENGINES="${ENGINES:-virtuoso oxigraph_http oxigraph ours}"
export DATA="${DATA:-/tmp/bench-data}"
out="${RESULTS:-/tmp/rkg-query-mix}"
export RESULTS="$out/results"
export RUN_TIMEOUT="${RUN_TIMEOUT:-3600}"
queries="$out/queries"
mkdir -p "$queries" "$RESULTS"
rm -f "$queries"/*.rq
for f in "$kit"/queries/*.rq "$here"/mix/*.rq; do
  name="$(basename "$f" .rq)"
  if [ -n "${ONLY:-}" ]; then
    keep=0
    for o in $ONLY; do case "$name" in "$o"*) keep=1 ;; esac; done
    [ "$keep" = 1 ] || continue
  fi
  ln -s "$f" "$queries/"
done
if [ -z "${REPORT_ONLY:-}" ]; then
  if [[ " $ENGINES " == *" ours "* ]]; then
    [ -x "$build/server/rkgd" ] && [ -x "$build/server/rkg" ] ||
      { echo "build rkgd and rkg first (RKG_BUILD_DIR=$build)" >&2; exit 1; }
  fi
  for n in $SCALES; do
    [ -f "$DATA/tasks-$n/manifest.json" ] ||
      python3 "$kit/gen_history.py" --tasks "$n" --out "$DATA/tasks-$n" >&2
  done
  port="${RKG_BENCH_PORT:-7878}"
  db="$out/rkg-{tasks}.db"
  export OURS_NAME=rkg OURS_ENDPOINT="http://127.0.0.1:$port/sparql"
  export OURS_LOAD_CMD="rm -f $db $db-wal $db-shm && $build/server/rkg load --quiet --db $db {nq}"
  # The peers' query threads run in the normal scheduling class: so do rkgd's here (by default
  # they run at SCHED_IDLE, which under a shared machine's load gets them almost no CPU).
  export OURS_SERVE_CMD="$build/server/rkgd --db $db --port $port --union-default-graph --log-level warn --query-nice-only --query-nice 0"
  # BENCH_QUERIES: every runner and the kit's report read these .rq files; no write phase.
  BENCH_QUERIES="$queries" WRITE_SECONDS=0 SKIP_GEN=1 bash "$kit/run_all.sh" >&2
fi
raw="$(ls -d "$RESULTS"/raw-* | grep -v -- '-rep' | sort | tail -n 1)"
python3 "$here/mix_report.py" --raw "$raw" --queries "$queries" --kit "$kit"
