# SPDX-License-Identifier: MIT
"""The live task view over a long 1 kHz task (a measurement, not a ctest test):

    RKGD=build/server/rkgd PYTHONPATH=tests/integration/http /usr/bin/python3 \\
        tests/integration/console/soak.py [SECONDS] [RATE_HZ]

Starts rkgd, submits a 50-node task (Repeat > Sequence of 48 Sleep 20 ms leaves) ticking at
RATE_HZ (default 1000) for SECONDS (default 120), opens its view in headless Chromium and
prints, every 10 s: the JS heap in use, the DOM's element count, redraws and store reads per
second, SSE events received. Memory and DOM must stay flat, redraws at or under ~30/s.
"""
import json
import os
import shutil
import sys
import tempfile
import time

from rkgd_harness import Rkgd
from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service

seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 120
rate = float(sys.argv[2]) if len(sys.argv) > 2 else 1000

work = tempfile.mkdtemp(prefix="rkg_console_soak_")
server = Rkgd("--no-robot", workdir=work)
leaves = [{"type": "Sleep", "name": f"n{i}", "params": {"sleepMs": 20}} for i in range(48)]
task = {"id": "soak", "tickRate": rate,
        "tree": {"type": "Repeat", "name": "loop", "params": {"numCycles": max(1, round(seconds / 0.96)) + 2},
                 "children": [{"type": "Sequence", "name": "root", "children": leaves}]}}
r = server.request("POST", "/tasks", json.dumps(task), {"Content-Type": "application/json"})
assert r.status == 201, r.text

options = Options()
options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
            "--window-size=1400,1000", "--enable-precise-memory-info",
            f"--user-data-dir={os.path.join(work, 'chromium')}"):
    options.add_argument(arg)
driver = webdriver.Chrome(service=Service(shutil.which("chromedriver") or "/usr/bin/chromedriver"), options=options)
try:
    driver.get(server.url("/ui/tasks/soak"))
    time.sleep(3)
    probe = ("return {heap: performance.memory.usedJSHeapSize, dom: document.getElementsByTagName('*').length,"
             " stats: Object.assign({}, window.rkgStats), state: document.getElementById('state')?.textContent};")
    first = last = driver.execute_script(probe)
    t_last = t0 = time.monotonic()
    print(f"{'t/s':>5} {'heap MB':>8} {'DOM':>5} {'redraws/s':>9} {'reads/s':>7} {'SSE/s':>6} {'read ms':>7}  state")
    while time.monotonic() - t0 < seconds:
        time.sleep(10)
        now = driver.execute_script(probe)
        dt = time.monotonic() - t_last
        s, p = now["stats"], last["stats"]
        print(f"{time.monotonic() - t0:5.0f} {now['heap'] / 1e6:8.2f} {now['dom']:5d} "
              f"{(s['redraws'] - p['redraws']) / dt:9.1f} {(s['polls'] - p['polls']) / dt:7.1f} "
              f"{(s['sseEvents'] - p['sseEvents']) / dt:6.0f} {s['lastPollMs']:7}  {now['state']}", flush=True)
        last, t_last = now, time.monotonic()
        if now["state"] != "Executing":
            break
    driver.execute_script("if (window.gc) gc();")
    print(f"heap {first['heap'] / 1e6:.2f} -> {last['heap'] / 1e6:.2f} MB, DOM {first['dom']} -> {last['dom']} elements")
finally:
    driver.quit()
    server.close()
    shutil.rmtree(work, ignore_errors=True)
