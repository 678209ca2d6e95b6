#!/bin/bash
# SPDX-License-Identifier: MIT
# The systemd unit's sandbox lets rkgd do its work: rkgd runs under strace through a session
# that exercises every thread (queries at SCHED_IDLE, an update, a Graph Store write, a task
# ticked by the real-time executor, SIGTERM), and every system call it made must pass the
# unit's SystemCallFilter (a call the filter refuses kills the service with SIGSYS). The
# unit must also permit the real-time priority rkgd asks for by default.
# Exits 77 (skip) without strace or systemd-analyze.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
unit="$root/deploy/rkgd.service"
for tool in strace systemd-analyze; do
  command -v "$tool" > /dev/null || { echo "SKIP: $tool is not installed"; exit 77; }
done
work=$(mktemp -d)
pid=
trap '[[ -n $pid ]] && kill $pid 2>/dev/null; rm -rf "$work"' EXIT

# The real-time class: rkgd's default priority must be within the unit's LimitRTPRIO, and
# RestrictRealtime= would refuse it.
default_prio=$("$RKGD" --help | sed -n 's/.*(default \([0-9]*\); 0: the.*/\1/p' | head -1)
[[ -n "$default_prio" ]] || { echo "rkgd --help names no default realtime priority"; exit 1; }
limit=$(sed -n 's/^LimitRTPRIO=\([0-9]*\)$/\1/p' "$unit")
if [[ "$default_prio" -gt 0 ]]; then
  [[ -n "$limit" && "$limit" -ge "$default_prio" ]] ||
    { echo "FAIL: LimitRTPRIO='$limit' is below rkgd's default realtime-priority $default_prio"; exit 1; }
  if grep -q '^RestrictRealtime=yes' "$unit"; then
    echo "FAIL: RestrictRealtime=yes refuses rkgd's realtime-priority $default_prio"; exit 1
  fi
fi

# The calls the unit allows: its allow lists minus its deny lists, groups expanded.
expand() {  # prints the system calls of the names/groups given
  local name
  for name in "$@"; do
    if [[ $name == @* ]]; then
      systemd-analyze syscall-filter "$name" 2>/dev/null |
        sed -e 's/#.*//' -e 's/^[[:space:]]*//' | tail -n +2 | grep -v '^$' |
        while read -r member; do expand "$member"; done
    else
      echo "$name"
    fi
  done
}
: > "$work/allow"
: > "$work/deny"
while read -r line; do
  value=${line#SystemCallFilter=}
  if [[ $value == "~"* ]]; then
    # shellcheck disable=SC2086
    expand ${value#\~} >> "$work/deny"
  else
    # shellcheck disable=SC2086
    expand $value >> "$work/allow"
  fi
done < <(grep '^SystemCallFilter=' "$unit")
sort -u -o "$work/allow" "$work/allow"
sort -u -o "$work/deny" "$work/deny"
[[ -s "$work/allow" ]] || { echo "SKIP: systemd-analyze lists no system calls here"; exit 77; }

port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
# As the unit runs it: not root (SQLite, for one, changes file owners only as root), with the
# unit's LimitRTPRIO.
as_service=()
if [[ $(id -u) == 0 ]]; then
  chmod 0777 "$work"
  as_service=(setpriv --reuid=65534 --regid=65534 --clear-groups)
  # Raising the limit needs CAP_SYS_RESOURCE, which a container may not grant; without it the
  # writer's attempt is still traced (refused with EPERM, not by the filter).
  if prlimit "--rtprio=${limit:-0}" true 2> /dev/null; then
    as_service=(prlimit "--rtprio=${limit:-0}" "${as_service[@]}")
  fi
fi
strace -f -qq -o "$work/trace" "${as_service[@]}" "$RKGD" --db "$work/d.db" --port "$port" \
  --no-robot --realtime-priority "${default_prio:-5}" 2> "$work/log" &
pid=$!
python3 - "$port" <<'PY'
import json, sys, time, urllib.error, urllib.parse, urllib.request
base = f"http://127.0.0.1:{sys.argv[1]}"
def call(method, path, body=None, ctype=None):
    req = urllib.request.Request(base + path, data=body, method=method)
    if ctype:
        req.add_header("Content-Type", ctype)
    with urllib.request.urlopen(req, timeout=30) as r:
        return r.status, r.read()
for _ in range(300):
    try:
        call("GET", "/health")
        break
    except OSError:
        time.sleep(0.1)
else:
    sys.exit("rkgd did not answer")
q = urllib.parse.urlencode({"query": "SELECT (COUNT(*) AS ?n) WHERE { GRAPH ?g { ?s ?p ?o } }"})
for _ in range(5):
    call("GET", "/sparql?" + q)
call("POST", "/sparql", b"INSERT DATA { <urn:a> <urn:b> 1 }", "application/sparql-update")
call("PUT", "/data?graph=urn:g", b"<urn:x> <urn:y> <urn:z> .", "text/turtle")
task = {"id": "sys", "tickRate": 100, "tree": {"type": "Repeat", "params": {"numCycles": 20},
        "children": [{"type": "AlwaysSuccess"}]}}
status, _ = call("POST", "/tasks", json.dumps(task).encode(), "application/json")
assert status == 201, status
deadline = time.time() + 60
while time.time() < deadline:
    state = json.loads(call("GET", "/tasks/sys")[1])["state"]
    if state not in ("Queued", "Executing"):
        break
    time.sleep(0.1)
assert state == "Succeeded", state
PY
# SIGTERM to rkgd itself (strace's child); strace ends with it.
kill -TERM "$(pgrep -P "$pid" | head -1)"
wait "$pid"
pid=
grep -q "stopped" "$work/log" || { cat "$work/log"; echo "FAIL: rkgd did not stop cleanly"; exit 1; }
if grep -q "realtime-priority.*not permitted" "$work/log" && [[ ${as_service[0]:-} == prlimit ]]; then
  cat "$work/log"; echo "FAIL: the unit's LimitRTPRIO did not permit the real-time class"; exit 1
fi
# Names of the calls made ("123 name(" or "123 <... name resumed>").
# Only rkgd's own: from its execve on (setpriv's calls before it are not the service's).
start=$(grep -n "execve(\"$RKGD\"" "$work/trace" | tail -1 | cut -d: -f1)
tail -n +"${start:-1}" "$work/trace" |
  sed -n -e 's/^[0-9]\+ \+\([a-z0-9_]\+\)(.*/\1/p' -e 's/^[0-9]\+ \+<\.\.\. \([a-z0-9_]\+\) resumed>.*/\1/p' |
  sort -u > "$work/used"
[[ $(wc -l < "$work/used") -gt 20 ]] || { echo "FAIL: strace recorded too few calls"; exit 1; }
grep -q '^sched_setscheduler$' "$work/used" || { echo "FAIL: no scheduling call was traced"; exit 1; }
refused=$( (comm -23 "$work/used" "$work/allow"; comm -12 "$work/used" "$work/deny") | sort -u)
if [[ -n "$refused" ]]; then
  echo "FAIL: the unit's SystemCallFilter refuses calls rkgd makes:" $refused
  exit 1
fi
echo "rkgd made $(wc -l < "$work/used") distinct system calls; the unit allows all of them"
