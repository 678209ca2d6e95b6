#!/bin/bash
# SPDX-License-Identifier: MIT
# Issue 5's executor benchmark through the real server: rkgd (no robot, real-time ticks) runs
# a 50-node task submitted over REST (Repeat > Sequence of 48 Sleep leaves of 20 ms: three
# nodes ticked per tick) at 1 kHz for SECONDS, while READERS SPARQL clients query its live
# history over HTTP (the executor bench's four queries, each client: query, pause 10 ms).
# Reports ticks/s, commits, tick-to-commit quantiles from rkgd's /metrics and the clients'
# latencies. Nothing is asserted about time.
#
#   bash tests/bench/executor/rkgd_http_bench.sh        # DURATION=60 READERS=4
# Settings: DURATION, READERS, RATE (1000), RKG_BUILD_DIR (default build/), PORT (17995),
# RKGD_ARGS (more rkgd flags, e.g. "--group-commit-gather-us 2000").
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
build="${RKG_BUILD_DIR:-$root/build}"
[ -x "$build/server/rkgd" ] || { echo "build first (bash deploy/build.sh)" >&2; exit 1; }
seconds="${DURATION:-60}"
readers="${READERS:-4}"
rate="${RATE:-1000}"
port="${PORT:-17995}"
work=$(mktemp -d)
pid=
trap '[[ -n $pid ]] && { kill $pid 2>/dev/null; tail -5 "$work/rkgd.log" >&2; }; rm -rf "$work"' EXIT
# shellcheck disable=SC2086
"$build/server/rkgd" --db "$work/bench.db" --port "$port" --no-robot --no-kb --log-level "${LOG_LEVEL:-warn}" \
  ${RKGD_ARGS:-} 2> "$work/rkgd.log" &
pid=$!
python3 - "$port" "$seconds" "$readers" "$rate" <<'PY'
import http.client, json, sys, threading, time, urllib.parse
from datetime import datetime, timedelta, timezone

port, seconds, readers, rate = int(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])

def conn():
    return http.client.HTTPConnection("127.0.0.1", port, timeout=600)

def call(c, method, path, body=None, headers=None):
    c.request(method, path, body, headers or {})
    r = c.getresponse()
    return r.status, r.read()

c = conn()
for _ in range(300):
    try:
        call(c, "GET", "/health")
        break
    except OSError:
        time.sleep(0.1)
        c = conn()
else:
    sys.exit("rkgd did not answer")

leaves = [{"type": "Sleep", "name": f"n{i}", "params": {"sleepMs": 20}} for i in range(48)]
cycles = max(1, round(seconds / (48 * 20 / 1000)))
task = {"id": "bench", "actor": "robot_1", "place": "table", "tickRate": rate,
        "tree": {"type": "Repeat", "name": "loop", "params": {"numCycles": cycles},
                 "children": [{"type": "Sequence", "name": "root", "children": leaves}]}}

P = ("PREFIX sem: <http://semanticweb.cs.vu.nl/2009/11/sem/>\n"
     "PREFIX kgs: <https://w3id.org/rkg/kgs#>\nPREFIX revt: <https://w3id.org/rkg/revt#>\n"
     "PREFIX xsd: <http://www.w3.org/2001/XMLSchema#>\n")
G = "GRAPH <https://w3id.org/rkg/graph/history/bench> "
QUERIES = [
    P + "SELECT ?e ?s WHERE { " + G + "{ ?e sem:hasTimeStamp ?t ; kgs:hasStatus ?s FILTER(?t >= %NOW%) } }",
    P + "SELECT ?e ?i ?s WHERE { " + G + "{ revt:bench_root sem:hasSubEvent ?e . ?e kgs:tickIndex ?i ; "
        "kgs:hasStatus ?s } } ORDER BY DESC(?i) LIMIT 10",
    P + "SELECT ?node (MAX(?i) AS ?last) WHERE { " + G + "{ ?node sem:hasSubEvent ?e . ?e sem:hasTimeStamp ?t ; "
        "kgs:tickIndex ?i FILTER(?t >= %NOW%) } } GROUP BY ?node",
    P + "SELECT (COUNT(*) AS ?n) WHERE { " + G + "{ ?a kgs:nextEvent ?b . ?a sem:hasTimeStamp ?t FILTER(?t >= %NOW%) } }",
]
done = threading.Event()
lat, failures, rows = [], [0], [0]
lock = threading.Lock()

def client(k):
    c = conn()
    mine = []
    n = k
    while not done.is_set():
        now = (datetime.now(timezone.utc) - timedelta(seconds=1)).strftime("%Y-%m-%dT%H:%M:%S.%f")[:-3] + "Z"
        q = QUERIES[n % len(QUERIES)].replace("%NOW%", f'"{now}"^^xsd:dateTime')
        n += 1
        t0 = time.perf_counter()
        try:
            status, body = call(c, "POST", "/sparql", urllib.parse.urlencode({"query": q}),
                                {"Content-Type": "application/x-www-form-urlencoded", "Accept": "text/csv"})
            if status != 200:
                raise RuntimeError(f"{status}: {body[:200]!r}")
            with lock:
                rows[0] += max(0, body.count(b"\n") - 1)
        except Exception as e:  # noqa: BLE001 - counted and reported
            with lock:
                failures[0] += 1
                if failures[0] == 1:
                    print("query failed:", e, file=sys.stderr)
            c = conn()
        mine.append(time.perf_counter() - t0)
        time.sleep(0.01)
    with lock:
        lat.extend(mine)

status, body = call(c, "POST", "/tasks", json.dumps(task), {"Content-Type": "application/json"})
if status != 201:
    sys.exit(f"submit: {status} {body!r}")
t0 = time.time()
threads = [threading.Thread(target=client, args=(k,)) for k in range(readers)]
for t in threads:
    t.start()
state = "Queued"
while state in ("Queued", "Executing"):
    time.sleep(0.2)
    state = json.loads(call(c, "GET", "/tasks/bench")[1])["state"]
elapsed = time.time() - t0
done.set()
for t in threads:
    t.join()
c = conn()  # the server may have closed the idle one meanwhile
summary = json.loads(call(c, "GET", "/tasks/bench")[1])
metrics = call(c, "GET", "/metrics")[1].decode()

def metric(name):
    return float(next(l for l in metrics.splitlines() if l.startswith(name + " ")).split()[1])

q = {x: metric(f'rkg_executor_tick_to_commit_seconds{{quantile="{x}"}}') * 1e3 for x in ("0.5", "0.99", "1")}
batches = metric("rkg_executor_tick_batches_total")
commits = metric("rkg_commits_total")
lat.sort()
pick = lambda f: lat[min(len(lat) - 1, int(f * len(lat)))] * 1e3 if lat else 0
print(f"rkgd executor bench over HTTP: 50-node tree (Repeat > Sequence of 48 Sleep 20 ms), "
      f"{rate:.0f} Hz, {readers} HTTP SPARQL clients (pause 10 ms)")
print(f"  task {summary['state']} after {elapsed:.2f} s (submission to end, 0.2 s polling): "
      f"{batches:.0f} tick batches = {batches / elapsed:.0f} ticks/s; {commits:.0f} commits in rkgd")
print(f"  tick-to-commit p50 {q['0.5']:.2f} ms, p99 {q['0.99']:.2f} ms, max {q['1']:.2f} ms "
      f"(rkgd /metrics, within 3%)")
print(f"  clients: {len(lat)} queries ({len(lat) / elapsed:.0f}/s), {rows[0]} rows, {failures[0]} failures, "
      f"latency p50 {pick(0.5):.2f} ms, p99 {pick(0.99):.2f} ms")
PY
[[ -n "${KEEP_LOG:-}" ]] && cp "$work/rkgd.log" "$KEEP_LOG"
kill -TERM "$pid"
wait "$pid" || true
pid=
