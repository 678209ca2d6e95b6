#!/bin/bash
# SPDX-License-Identifier: MIT
# Smoke test of the SPARQL-only build (RKG_ONLY=server), run by deploy/test.sh: rkgd serves
# SPARQL Query, Update and the Graph Store Protocol, has no /tasks or /robot, and rkg loads
# and dumps a store. RKGD and RKG name the binaries.
set -euo pipefail
work=$(mktemp -d)
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"$RKGD" --db "$work/d.db" --port "$port" 2> "$work/log" &
pid=$!
trap 'kill $pid 2>/dev/null || true; rm -rf "$work"' EXIT
python3 - "$port" <<'PY'
import json, sys, time, urllib.error, urllib.parse, urllib.request
base = f"http://127.0.0.1:{sys.argv[1]}"
for _ in range(100):
    try:
        urllib.request.urlopen(base + "/health", timeout=2).read()
        break
    except OSError:
        time.sleep(0.1)
else:
    sys.exit("rkgd did not answer")
def post(path, body, ctype):
    req = urllib.request.Request(base + path, data=body.encode(), headers={"Content-Type": ctype})
    return urllib.request.urlopen(req).status
def select(q):
    req = urllib.request.Request(base + "/sparql?" + urllib.parse.urlencode({"query": q}),
                                 headers={"Accept": "application/sparql-results+json"})
    return json.loads(urllib.request.urlopen(req).read())["results"]["bindings"]
assert post("/sparql", "INSERT DATA { GRAPH <urn:g> { <urn:a> <urn:p> 1, 2 } }",
            "application/sparql-update") in (200, 204)
assert post("/data?graph=urn:h", "<urn:b> <urn:p> 3 .", "text/turtle") in (200, 201, 204)
rows = select("SELECT (SUM(?o) AS ?n) { GRAPH ?g { ?s <urn:p> ?o } }")
assert rows[0]["n"]["value"] == "6", rows
for path in ("/tasks", "/robot"):
    try:
        urllib.request.urlopen(base + path)
        sys.exit(path + " answered 200 in a SPARQL-only build")
    except urllib.error.HTTPError as e:
        assert e.code == 404, (path, e.code)
PY
kill "$pid"
wait "$pid" || true
"$RKG" dump --db "$work/d.db" > "$work/dump.nq"
grep -q '<urn:b> <urn:p> "3"' "$work/dump.nq"
echo "partial smoke: ok"
