#!/bin/bash
# SPDX-License-Identifier: MIT
# rkgd starts on a free loopback port, answers /health and /stats, and stops on SIGTERM.
set -euo pipefail
work=$(mktemp -d)
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"$RKGD" --db "$work/d.db" --port "$port" 2> "$work/log" &
pid=$!
trap 'kill $pid 2>/dev/null || true; rm -rf "$work"' EXIT
python3 - "$port" <<'PY'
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
assert stats["quads"] == 0, stats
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
echo "rkgd stopped cleanly"
