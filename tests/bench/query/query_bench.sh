#!/bin/bash
# SPDX-License-Identifier: MIT
# In-process query benchmark: the shared kit's query mix (../shared/bench/queries) on the
# robot-history dataset through rkg_query_bench, printed as a markdown table of per-query
# medians (wall and thread CPU). Generates and loads the data on first use.
# Usage: bash tests/bench/query/query_bench.sh
#   env: BUILD=build (build dir with rkg_query_bench), TASKS=1000, REPEAT=11,
#        DATA=/tmp/bench-data, DB=/tmp/rkg-query-bench-$TASKS.db, QUERIES=<kit>/queries
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
kit="${RKG_BENCH_DIR:-$root/../shared/bench}"
BUILD="${BUILD:-$root/build}"
TASKS="${TASKS:-1000}"
REPEAT="${REPEAT:-11}"
DATA="${DATA:-/tmp/bench-data}"
DB="${DB:-/tmp/rkg-query-bench-$TASKS.db}"
QUERIES="${QUERIES:-$kit/queries}"
bench="$BUILD/query/eval/rkg_query_bench"
if [ ! -x "$bench" ]; then
  echo "building rkg_query_bench in $BUILD" >&2
  cmake -S "$root" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$BUILD" --target rkg_query_bench -j2 >/dev/null
fi
nq="$DATA/tasks-$TASKS/history.nq"
[ -f "$nq" ] || python3 "$kit/gen_history.py" --tasks "$TASKS" --out "$DATA/tasks-$TASKS" >&2
if [ ! -f "$DB" ]; then
  # Load into a temporary name first so an interrupted load never leaves a partial store.
  rm -f "$DB.part"*
  "$bench" --db "$DB.part" --load "$nq" --repeat 1 >/dev/null
  mv "$DB.part" "$DB"
  rm -f "$DB.part"*
fi
echo "### rkg in-process query latency ($TASKS tasks, median of $REPEAT runs)"
echo
echo "$(date -u '+%F %H:%M UTC'), load average $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores;" \
  "union default graph; times include decoding every answer term (no serialisation)."
echo
"$bench" --db "$DB" --union --repeat "$REPEAT" --markdown "$QUERIES"/*.rq
