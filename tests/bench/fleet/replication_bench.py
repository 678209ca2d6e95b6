#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Replication benchmark (issue 16): one rkgd ticking a 50-node tree at 1 kHz (issue 5's task:
Repeat > Sequence of 48 Sleep leaves of 20 ms, ~21 quads a tick) replicates to a private
Virtuoso on loopback.

  1. Virtuoso's own INSERT DATA rate: tick-like quads in requests of BATCH quads, posted
     back to back by one client for 10 s (the ceiling of any shipper).
  2. The task without --upstream: ticks/s and tick-to-commit quantiles (rkgd /metrics).
  3. The same with --upstream: the same figures, the shipper's quads/s, and its lag sampled
     every 100 ms (rkg_upstream_lag_seconds: p50, p99, max) while Virtuoso is up.
  4. With --upstream, Virtuoso SIGKILLed for OUTAGE s at 15 s and started again: the backlog
     at restart and how long after Virtuoso answers again it takes to drain (lag < 1 s and
     no rows pending).

  python3 tests/bench/fleet/replication_bench.py   # DURATION=60 OUTAGE=30 BATCH=500
Settings: RKG_BUILD_DIR (default build/), DURATION, OUTAGE, BATCH. Nothing is asserted; the
figures are printed (copy them to tests/bench/fleet/README.md with the machine's load).
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tests", "integration", "fleet"))
sys.path.insert(0, os.path.join(ROOT, "tests", "integration", "http"))
import virtuoso  # noqa: E402
from rkgd_harness import Rkgd  # noqa: E402

BUILD = os.environ.get("RKG_BUILD_DIR", os.path.join(ROOT, "build"))
os.environ.setdefault("RKGD", os.path.join(BUILD, "server", "rkgd"))
DURATION = float(os.environ.get("DURATION", "60"))
OUTAGE = float(os.environ.get("OUTAGE", "30"))
BATCH = int(os.environ.get("BATCH", "500"))


def log(msg):
    print("[%s] %s" % (time.strftime("%H:%M:%S"), msg), flush=True)


def quantile(xs, q):
    if not xs:
        return float("nan")
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(q * len(xs)))]


def virtuoso_rate(virt, seconds=10.0):
    """INSERT DATA of tick-like quads (subject per event, 7 predicates, dateTime/int/IRI objects)."""
    sent, t0, i = 0, time.time(), 0
    while time.time() - t0 < seconds:
        lines = []
        for _ in range(BATCH // 7):
            i += 1
            e = "<http://bench/e%d>" % i
            lines.append("%s <http://bench/p0> <http://bench/node%d> ." % (e, i % 50))
            lines.append('%s <http://bench/p1> "%d"^^<http://www.w3.org/2001/XMLSchema#integer> .'
                         % (e, i))
            lines.append('%s <http://bench/p2> "2026-12-24T00:00:%02d.%03dZ"^^'
                         '<http://www.w3.org/2001/XMLSchema#dateTime> .' % (e, i % 60, i % 1000))
            lines.append("%s <http://bench/p3> <http://bench/Success> ." % e)
            lines.append("%s <http://bench/p4> <http://bench/tick%d> ." % (e, i // 3))
            lines.append('%s <http://bench/p5> "%d"^^<http://www.w3.org/2001/XMLSchema#integer> .'
                         % (e, i // 3))
            lines.append("<http://bench/node%d> <http://bench/p6> %s ." % (i % 50, e))
        virt.update("INSERT DATA { GRAPH <http://bench/rate> { %s } }" % "\n".join(lines),
                    timeout=300)
        sent += len(lines)
    dt = time.time() - t0
    virt.update("DROP SILENT GRAPH <http://bench/rate>", timeout=300)
    return sent / dt


def task(rate=1000):
    leaves = [{"type": "Sleep", "name": "n%d" % i, "params": {"sleepMs": 20}} for i in range(48)]
    cycles = max(1, round(DURATION / (48 * 20 / 1000)))
    return {"id": "bench", "actor": "robot_1", "place": "table", "tickRate": rate,
            "tree": {"type": "Repeat", "name": "loop", "params": {"numCycles": cycles},
                     "children": [{"type": "Sequence", "name": "root", "children": leaves}]}}


def metrics(robot):
    out = {}
    for line in robot.request("GET", "/metrics", timeout=10).text.splitlines():
        if line and not line.startswith("#"):
            k, v = line.rsplit(" ", 1)
            out[k] = float(v)
    return out


def run(work, name, upstream=None, virt=None, outage_at=None):
    d = os.path.join(work, name)
    os.makedirs(d)
    flags = ["--no-robot", "--no-kb", "--log-level", "warn"]
    if upstream:
        flags += ["--upstream", upstream, "--upstream-graph-prefix", "http://bench/robot/"]
    robot = Rkgd(*flags, workdir=d)
    try:
        r = robot.request("POST", "/tasks", json.dumps(task()), {"Content-Type": "application/json"})
        assert r.status in (200, 201), r.text
        t0 = time.time()
        lags, samples = [], []
        down_at = back_at = backlog = drained_at = done_at = None
        while True:
            time.sleep(0.1)
            now = time.time() - t0
            m = metrics(robot)
            if upstream:
                lag = m.get("rkg_upstream_lag_seconds", 0)
                samples.append((now, lag, m.get("rkg_outbox_pending_rows", 0)))
                if outage_at is None or down_at is None:
                    lags.append(lag)
                if outage_at is not None and down_at is None and now >= outage_at:
                    virt.kill()
                    down_at = time.time() - t0
                    log("%s: virtuoso killed at %.1f s" % (name, down_at))
                if down_at is not None and back_at is None and now >= down_at + OUTAGE:
                    backlog = m.get("rkg_outbox_pending_rows", 0)
                    log("%s: restarting virtuoso, backlog %d rows" % (name, backlog))
                    took = virt.start()
                    back_at = time.time() - t0
                    log("%s: virtuoso answers again after %.1f s" % (name, took))
                if back_at is not None and drained_at is None and lag < 1.0 and \
                        m.get("rkg_outbox_pending_rows", 1) < 1000:
                    drained_at = time.time() - t0
            state = json.loads(robot.request("GET", "/tasks/bench").body)["state"]
            if state not in ("Queued", "Executing"):
                if done_at is None:
                    done_at = time.time() - t0
                # an outage run goes on until the backlog is gone (or 5 minutes more)
                if outage_at is None or drained_at is not None or now > done_at + 300:
                    break
        summary = json.loads(robot.request("GET", "/tasks/bench").body)
        elapsed = done_at or (time.time() - t0)
        if upstream:
            for _ in range(1200):
                m = metrics(robot)
                if m.get("rkg_outbox_pending_rows", 1) == 0:
                    break
                time.sleep(0.1)
        m = metrics(robot)
        res = {
            "ticks": summary.get("ticks"), "seconds": elapsed,
            "ticks_per_s": summary.get("ticks", 0) / elapsed,
            "t2c_p50_ms": m['rkg_executor_tick_to_commit_seconds{quantile="0.5"}'] * 1e3,
            "t2c_p99_ms": m['rkg_executor_tick_to_commit_seconds{quantile="0.99"}'] * 1e3,
            "t2c_max_ms": m['rkg_executor_tick_to_commit_seconds{quantile="1"}'] * 1e3,
        }
        if upstream:
            res.update({
                "sent_quads": m.get("rkg_upstream_sent_quads_total"),
                "sent_quads_per_s": m.get("rkg_upstream_sent_quads_total", 0) / elapsed,
                "requests": m.get("rkg_upstream_sent_requests_total"),
                "failed": m.get("rkg_upstream_failed_requests_total"),
                "lag_p50_s": quantile(lags, 0.5), "lag_p99_s": quantile(lags, 0.99),
                "lag_max_s": max(lags) if lags else float("nan"),
            })
            if outage_at is not None:
                res.update({"backlog_rows": backlog,
                            "drain_s_after_virtuoso_answers": (drained_at - back_at)
                            if drained_at and back_at else None})
        return res
    finally:
        robot.close()


def main():
    if not virtuoso.available():
        sys.exit("virtuoso-t / isql-vt not installed")
    work = tempfile.mkdtemp(prefix="rkg_fleet_bench_")
    virt = virtuoso.Virtuoso(os.path.join(work, "virtuoso"), buffers=60000)
    try:
        log("virtuoso up in %.1f s" % virt.start())
        load = os.getloadavg()
        rate = virtuoso_rate(virt)
        log("virtuoso INSERT DATA, %d-quad requests, one client: %.0f quads/s" % (BATCH, rate))
        off = run(work, "off")
        log("replication off: %s" % json.dumps(off))
        on = run(work, "on", virt.url)
        log("replication on:  %s" % json.dumps(on))
        out = run(work, "outage", virt.url, virt, outage_at=15)
        log("with a %.0f s outage: %s" % (OUTAGE, json.dumps(out)))
        print(json.dumps({"load_at_start": load, "load_at_end": os.getloadavg(),
                          "virtuoso_insert_quads_per_s": rate, "off": off, "on": on,
                          "outage": out}, indent=1))
    finally:
        virt.stop()
        import shutil
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
