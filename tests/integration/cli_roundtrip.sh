#!/bin/bash
# SPDX-License-Identifier: MIT
# rkg load -> rkg dump gives back the same dataset in every output syntax; a bad file loads
# nothing and names its line and column.
set -euo pipefail
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
python3 "$RKG_GEN_HISTORY" --tasks 30 --out "$work/data" >/dev/null
export LC_ALL=C
sort -u "$work/data/history.nq" > "$work/want.nq"

"$RKG" load --quiet --db "$work/a.db" "$work/data/history.nq"
"$RKG" dump --db "$work/a.db" | sort > "$work/got.nq"
cmp "$work/want.nq" "$work/got.nq"
echo "nq round trip ok ($(wc -l < "$work/want.nq") quads)"

# TriG out, TriG in, N-Quads out: still the same dataset.
"$RKG" dump --db "$work/a.db" --format trig --out "$work/all.trig"
"$RKG" load --quiet --db "$work/b.db" "$work/all.trig"
"$RKG" dump --db "$work/b.db" | sort > "$work/got2.nq"
cmp "$work/want.nq" "$work/got2.nq"
echo "trig round trip ok"

# One graph as Turtle, loaded back into that graph.
g="https://w3id.org/rkg/graph/history/task_7"
"$RKG" dump --db "$work/a.db" --graph "$g" --format ttl --out "$work/g.ttl"
"$RKG" load --quiet --db "$work/c.db" --graph "$g" "$work/g.ttl"
grep -F "<$g> ." "$work/want.nq" > "$work/want-g.nq"
"$RKG" dump --db "$work/c.db" | sort > "$work/got-g.nq"
cmp "$work/want-g.nq" "$work/got-g.nq"
echo "turtle graph round trip ok ($(wc -l < "$work/want-g.nq") quads)"

# A syntax error: exit 1, file:line:column, and nothing of that file in the store. Into a new
# store: no store at all; into an existing one: the store as it was.
{ head -n 500 "$work/data/history.nq"; echo '<http://s> <http://p> "unterminated .'; } > "$work/bad.nq"
if "$RKG" load --quiet --db "$work/d.db" "$work/bad.nq" 2> "$work/err"; then
  echo "bad file loaded" >&2; exit 1
fi
grep -q "bad.nq:501:" "$work/err" || { cat "$work/err" >&2; exit 1; }
[ ! -e "$work/d.db" ] && [ ! -e "$work/d.db.loading" ]
echo "bad file into a new store rejected: $(cat "$work/err")"
before=$("$RKG" stats --db "$work/c.db" | awk '$1=="quads"{print $2}')
if "$RKG" load --quiet --db "$work/c.db" "$work/bad.nq" 2> "$work/err"; then
  echo "bad file loaded" >&2; exit 1
fi
after=$("$RKG" stats --db "$work/c.db" --check | awk '$1=="quads"{print $2}')
[ "$before" = "$after" ]
echo "bad file into an existing store rejected, store unchanged ($after quads)"

# Page size: 1 KiB by default, --page-size for a new store, checked in the file's header
# (bytes 16-17, big-endian); a bad size is refused before anything is created.
pagesize() { python3 -c 'import sys; b=open(sys.argv[1],"rb").read(18); print(int.from_bytes(b[16:18],"big"))' "$1"; }
[ "$(pagesize "$work/a.db")" = 1024 ]
"$RKG" load --quiet --db "$work/e.db" --page-size 4096 "$work/g.ttl"
[ "$(pagesize "$work/e.db")" = 4096 ]
[ "$("$RKG" stats --db "$work/e.db" | awk '$1=="page"{print $3}')" = 4096 ]
"$RKG" dump --db "$work/e.db" --graph default | sort > "$work/got-e.nq"
[ "$(wc -l < "$work/got-e.nq")" = "$(wc -l < "$work/want-g.nq")" ]
if "$RKG" load --quiet --db "$work/f.db" --page-size 3000 "$work/g.ttl" 2> "$work/err"; then
  echo "page size 3000 accepted" >&2; exit 1
fi
grep -q "page-size" "$work/err" && [ ! -e "$work/f.db" ]
echo "page sizes ok (default 1024, --page-size 4096, 3000 refused)"
