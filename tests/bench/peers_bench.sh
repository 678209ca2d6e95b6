#!/bin/bash
# SPDX-License-Identifier: MIT
# The whole peer comparison in one run of ../shared/bench: bulk load, the query mix over HTTP,
# 12-triple write transactions and a reader under writes, for rkg (rkgd over HTTP, union
# default graph) next to Virtuoso, Oxigraph (and RDFlib when ENGINES names it).
# Usage: bash tests/bench/peers_bench.sh   (SCALES=1000 WRITE_SECONDS=10 ENGINES="virtuoso oxigraph ours"
#        RKG_BENCH_PORT=7878 RKG_BENCH_DB=/tmp/rkg-bench-{tasks}.db RKG_BUILD_DIR=build
#        RKG_LOAD_ARGS="--page-size 4096")
# The report is $RESULTS/peers-<date>.md (default RESULTS=/tmp/rkg-bench-results/peers-run).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
kit="${RKG_BENCH_DIR:-$root/../shared/bench}"
build="${RKG_BUILD_DIR:-$root/build}"
[ -x "$build/server/rkgd" ] && [ -x "$build/server/rkg" ] || { echo "build first (bash deploy/build.sh)" >&2; exit 1; }
port="${RKG_BENCH_PORT:-7878}"
export SCALES="${SCALES:-1000}" WRITE_SECONDS="${WRITE_SECONDS:-10}"
export ENGINES="${ENGINES:-virtuoso oxigraph ours}"
export RESULTS="${RESULTS:-/tmp/rkg-bench-results/peers-run}"
export OURS_NAME=rkg
export OURS_ENDPOINT="http://127.0.0.1:$port/sparql"
# The store file ({tasks} is the kit's): RKG_BENCH_DB lets two runs at once use their own.
default_db='/tmp/rkg-bench-{tasks}.db'  # (a brace inside ${:-} would end the expansion)
db="${RKG_BENCH_DB:-$default_db}"
# RKG_LOAD_ARGS: more `rkg load` flags (e.g. "--page-size 4096").
export OURS_LOAD_CMD="rm -f $db $db-wal $db-shm && $build/server/rkg load --quiet --db $db ${RKG_LOAD_ARGS:-} {nq}"
export OURS_SERVE_CMD="$build/server/rkgd --db $db --port $port --union-default-graph --log-level warn"
bash "$kit/run_all.sh"
