#!/bin/bash
# SPDX-License-Identifier: MIT
# kill -9 in the middle of a load leaves a consistent store holding none or all of the file.
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 "$RKG_BENCH_DIR/gen_history.py" --tasks 300 --out "$work/data" --no-nt >/dev/null
total=$(LC_ALL=C sort -u "$work/data/history.nq" | wc -l)
for delay in 0.3 0.8 1.5 never; do
  rm -f "$work"/s.db*
  "$RKG" load --quiet --db "$work/s.db" "$work/data/history.nq" &
  pid=$!
  if [ "$delay" = never ]; then
    wait "$pid"
  else
    sleep "$delay"
    kill -9 "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  fi
  [ -e "$work/s.db" ] || { echo "delay $delay: killed before the store existed"; continue; }
  out=$("$RKG" stats --db "$work/s.db" --check)
  quads=$(awk '$1 == "quads" {print $2}' <<< "$out")
  integrity=$(awk '$1 == "integrity" {print $2}' <<< "$out")
  echo "delay $delay: quads=$quads integrity=$integrity"
  [ "$integrity" = ok ]
  [ "$quads" = 0 ] || [ "$quads" = "$total" ]
  [ "$delay" != never ] || [ "$quads" = "$total" ]
done
