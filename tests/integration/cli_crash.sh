#!/bin/bash
# SPDX-License-Identifier: MIT
# kill -9 in the middle of a load leaves a consistent store holding none or all of the file:
# into an existing store (one WAL transaction) and into a new one (built aside, renamed).
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 "$RKG_GEN_HISTORY" --tasks 300 --out "$work/data" >/dev/null
total=$(LC_ALL=C sort -u "$work/data/history.nq" | wc -l)
echo '<http://example.org/s> <http://example.org/p> "seed" .' > "$work/seed.nt"

for delay in 0.3 0.8 1.5 never; do
  rm -f "$work"/s.db*
  "$RKG" load --quiet --db "$work/s.db" "$work/seed.nt" 2>/dev/null
  "$RKG" load --quiet --db "$work/s.db" "$work/data/history.nq" 2>/dev/null &
  pid=$!
  if [ "$delay" = never ]; then wait "$pid"; else
    sleep "$delay"; kill -9 "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true
  fi
  out=$("$RKG" stats --db "$work/s.db" --check)
  quads=$(awk '$1 == "quads" {print $2}' <<< "$out")
  integrity=$(awk '$1 == "integrity" {print $2}' <<< "$out")
  echo "existing store, kill after $delay s: quads=$quads integrity=$integrity"
  [ "$integrity" = ok ]
  [ "$quads" = 1 ] || [ "$quads" = $((total + 1)) ]
  [ "$delay" != never ] || [ "$quads" = $((total + 1)) ]
done

for delay in 0.3 1.0; do
  rm -f "$work"/n.db*
  "$RKG" load --quiet --db "$work/n.db" "$work/data/history.nq" 2>/dev/null &
  pid=$!
  sleep "$delay"; kill -9 "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true
  if [ -e "$work/n.db" ]; then
    out=$("$RKG" stats --db "$work/n.db" --check)
    quads=$(awk '$1 == "quads" {print $2}' <<< "$out")
    [ "$(awk '$1 == "integrity" {print $2}' <<< "$out")" = ok ] && [ "$quads" = "$total" ]
    echo "new store, kill after $delay s: the load had finished ($quads quads)"
  else
    echo "new store, kill after $delay s: no store at the path (partial build left aside)"
  fi
  # The next load starts over and completes.
  "$RKG" load --quiet --db "$work/n2.db" "$work/data/history.nq" 2>/dev/null
done
quads=$("$RKG" stats --db "$work/n2.db" --check | awk '$1 == "quads" {print $2}')
[ "$quads" = "$total" ]
