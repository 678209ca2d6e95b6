#!/bin/bash
# SPDX-License-Identifier: MIT
# rkgd starts on a free loopback port, answers /health and /stats, loads the schema into its
# own graph (and only once: a restart on the same store writes nothing), and stops on SIGTERM.
set -euo pipefail
work=$(mktemp -d)
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"$RKGD" --db "$work/d.db" --port "$port" 2> "$work/log" &
pid=$!
trap 'kill $pid 2>/dev/null || true; rm -rf "$work"' EXIT
python3 - "$port" "$work/quads" <<'PY'
import json, sys, time, urllib.request
port = sys.argv[1]
for _ in range(100):
    try:
        body = urllib.request.urlopen(f"http://127.0.0.1:{port}/health", timeout=2).read()
        break
    except OSError:
        time.sleep(0.1)
else:
    sys.exit("rkgd did not answer")
assert json.loads(body)["status"] == "ok", body
stats = json.loads(urllib.request.urlopen(f"http://127.0.0.1:{port}/stats").read())
assert stats["quads"] > 100, stats  # the schema graph
assert stats["pageSize"] == 1024, stats  # a new store: rkgd's default page-size
def ask(q):
    url = f"http://127.0.0.1:{port}/sparql?" + urllib.parse.urlencode({"query": q})
    req = urllib.request.Request(url, headers={"Accept": "application/sparql-results+json"})
    return json.loads(urllib.request.urlopen(req).read())["boolean"]
import urllib.parse
assert ask("""PREFIX kgs: <https://w3id.org/rkg/kgs#> PREFIX sem: <http://semanticweb.cs.vu.nl/2009/11/sem/>
  PREFIX rdfs: <http://www.w3.org/2000/01/rdf-schema#>
  ASK { GRAPH <https://w3id.org/rkg/graph/ontology> { kgs:GeometricConstraintEvent rdfs:subClassOf+ sem:Event } }""")
assert not ask("ASK { ?s ?p ?o }"), "the default graph of a fresh store is empty"
with open(sys.argv[2], "w") as f:
    f.write(str(stats["quads"]))
try:
    urllib.request.urlopen(f"http://127.0.0.1:{port}/nope")
    sys.exit("unknown route answered 200")
except urllib.error.HTTPError as e:
    assert e.code == 404, e.code
print("rkgd answered /health and /stats")
PY
kill -TERM "$pid"
wait "$pid"
grep -q "stopped" "$work/log"
grep -q "ontology: loaded" "$work/log"
echo "rkgd stopped cleanly"
# Restarted on the same store: the unchanged schema is not written again.
"$RKGD" --db "$work/d.db" --port "$port" 2> "$work/log2" &
pid=$!
python3 - "$port" "$(cat "$work/quads")" <<'PY'
import json, sys, time, urllib.request
port, before = sys.argv[1], int(sys.argv[2])
for _ in range(100):
    try:
        stats = json.loads(urllib.request.urlopen(f"http://127.0.0.1:{port}/stats", timeout=2).read())
        break
    except OSError:
        time.sleep(0.1)
else:
    sys.exit("rkgd did not answer after a restart")
assert stats["quads"] == before, (stats, before)
PY
kill -TERM "$pid"
wait "$pid"
grep -q "ontology: unchanged" "$work/log2"
echo "restart left the schema graph as it was"
