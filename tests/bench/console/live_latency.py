#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""How far behind the live task view's node statuses are while the store is busy (issue 15):

    RKGD=build/server/rkgd /usr/bin/python3 tests/bench/console/live_latency.py \\
        [--seconds 60] [--readers 4] [--rate 1000] [--modes route,sparql]

Starts its own rkgd (--no-robot, a free loopback port, a fresh store under /tmp), a 50-node
task ticking at RATE Hz (Repeat > Sequence of 48 Sleep 20 ms leaves) and READERS clients
that query the task's history back to back (a COUNT of its events: a scan that grows with
the run, holding the query threads), then opens the task's view in headless Chromium, once
per mode, for SECONDS each:
  route  - the view's store reads through GET /ui/api/statuses (the default);
  sparql - the same reads as SPARQL queries whose text changes every poll (?reads=sparql,
           the way the view read before the route).
Samples window.rkgStats every 250 ms and prints per mode: store reads done, their round
trip (median, p95, max) and the lag of the shown statuses behind the stream's tick (ticks,
= ms at 1 kHz; median, p95, max), with the load average.
"""
import argparse
import json
import os
import shutil
import statistics
import sys
import tempfile
import threading
import time
import urllib.parse
import urllib.request

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "integration", "http"))
from rkgd_harness import Rkgd  # noqa: E402
from selenium import webdriver  # noqa: E402
from selenium.webdriver.chrome.options import Options  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402


def pct(values, q):
    if not values:
        return float("nan")
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60)
    ap.add_argument("--readers", type=int, default=4)
    ap.add_argument("--rate", type=float, default=1000)
    ap.add_argument("--modes", default="route,sparql")
    args = ap.parse_args()

    work = tempfile.mkdtemp(prefix="rkg_console_latency_")
    server = Rkgd("--no-robot", workdir=work)
    leaves = [{"type": "Sleep", "name": f"n{i}", "params": {"sleepMs": 20}} for i in range(48)]
    modes = args.modes.split(",")
    total = args.seconds * len(modes) + 60
    task = {"id": "lat", "tickRate": args.rate,
            "tree": {"type": "Repeat", "name": "loop", "params": {"numCycles": round(total / 0.96) + 20},
                     "children": [{"type": "Sequence", "name": "root", "children": leaves}]}}
    r = server.request("POST", "/tasks", json.dumps(task), {"Content-Type": "application/json"})
    assert r.status == 201, r.text
    history = json.loads(r.text)["historyGraph"]

    stop = threading.Event()
    answered = [0]
    query = ("SELECT (COUNT(*) AS ?n) WHERE { GRAPH <%s> { ?e <https://w3id.org/rkg/kgs#tickIndex> ?i } }" % history)

    def reader():
        body = urllib.parse.urlencode({"query": query}).encode()
        while not stop.is_set():
            req = urllib.request.Request(server.url("/sparql"), body,
                                         {"Content-Type": "application/x-www-form-urlencoded",
                                          "Accept": "application/sparql-results+json"})
            try:
                with urllib.request.urlopen(req, timeout=60) as res:
                    res.read()
                answered[0] += 1
            except Exception:
                time.sleep(0.1)

    threads = [threading.Thread(target=reader, daemon=True) for _ in range(args.readers)]
    for t in threads:
        t.start()

    options = Options()
    options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1400,1000", "--no-first-run", "--disable-background-networking",
                "--disable-component-update", "--disable-sync",
                f"--user-data-dir={os.path.join(work, 'chromium')}"):
        options.add_argument(arg)
    driver = webdriver.Chrome(service=Service(shutil.which("chromedriver") or "/usr/bin/chromedriver"), options=options)
    try:
        time.sleep(5)  # some history first
        for mode in modes:
            driver.get(server.url("/ui/tasks/lat" + ("?reads=sparql" if mode == "sparql" else "")))
            time.sleep(3)
            lags, trips = [], []
            seen_polls = 0
            load = []
            q0 = answered[0]
            t0 = time.monotonic()
            while time.monotonic() - t0 < args.seconds:
                time.sleep(0.25)
                s = driver.execute_script("return Object.assign({}, window.rkgStats);")
                if not s or s.get("polledUpTo", -1) < 0:
                    continue
                lags.append(s["tick"] - s["polledUpTo"])
                if s["polls"] > seen_polls:
                    seen_polls = s["polls"]
                    trips.append(s["lastPollMs"])
                load.append(os.getloadavg()[0])
            s = driver.execute_script("return Object.assign({}, window.rkgStats);")
            print(f"{mode}: {s['polls'] if s else 0} store reads in {args.seconds:.0f} s; read round trip ms median "
                  f"{pct(trips, 0.5)}, p95 {pct(trips, 0.95)}, max {max(trips, default=float('nan'))}; "
                  f"lag behind the stream (ticks) median {pct(lags, 0.5)}, p95 {pct(lags, 0.95)}, "
                  f"max {max(lags, default=float('nan'))}; {answered[0] - q0} reader queries answered; "
                  f"load average {statistics.mean(load) if load else float('nan'):.1f} "
                  f"(min {min(load, default=0):.1f}, max {max(load, default=0):.1f})", flush=True)
            if not lags:
                print(f"{mode}: the view never read the store in {args.seconds:.0f} s", flush=True)
    finally:
        stop.set()
        driver.quit()
        server.close()
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
