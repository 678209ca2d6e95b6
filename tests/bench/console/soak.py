#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The console's live task view over a long 1 kHz task, sampled every minute (issue 15):

    RKGD=build/server/rkgd /usr/bin/python3 tests/bench/console/soak.py \\
        [--duration 3600] [--sample 60] [--rate 1000] [--out soak.json]

Starts its own rkgd (--no-robot, a free loopback port, a fresh store under /tmp), submits the
executor bench's 50-node tree (Repeat > Sequence of 48 Sleep 20 ms leaves) ticking at RATE Hz
for DURATION seconds, opens its view /ui/tasks/soak in headless Chromium (Debian chromium,
chromium-driver, python3-selenium) and prints a row every SAMPLE seconds: VmRSS of rkgd and
of the tab's renderer process (from /proc), the tab's JS heap, its DOM element count, redraws,
store reads and SSE events a second, the last store read's round trip and how far the shown
statuses lag the stream's tick. At the end: each RSS's range after the first sample and
whether it stayed within 10% of that sample ("flat"). Exit 1 when one did not.
"""
import argparse
import json
import os
import shutil
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "integration", "http"))
from rkgd_harness import Rkgd  # noqa: E402
from selenium import webdriver  # noqa: E402
from selenium.webdriver.chrome.options import Options  # noqa: E402
from selenium.webdriver.chrome.service import Service  # noqa: E402


def rss_kib(pid, field="VmRSS"):
    """A memory figure of /proc/PID/status in KiB (VmRSS; RssAnon: without the mapped store
    file, whose pages count in VmRSS as the history grows)."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith(field + ":"):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def descendants(pid):
    """Every process below `pid` (from /proc's PPid fields)."""
    children = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/status") as f:
                ppid = next(int(line.split()[1]) for line in f if line.startswith("PPid:"))
        except (OSError, StopIteration):
            continue
        children.setdefault(ppid, []).append(int(entry))
    out, todo = [], [pid]
    while todo:
        p = todo.pop()
        for c in children.get(p, []):
            out.append(c)
            todo.append(c)
    return out


def renderers(root_pid):
    """The Chromium renderer processes below chromedriver (one tab: its renderer is the one with
    the largest RSS; spare and extension renderers stay small)."""
    out = []
    for p in descendants(root_pid):
        try:
            with open(f"/proc/{p}/cmdline", "rb") as f:
                cmd = f.read()  # Chromium rewrites its children's command lines: one string
        except OSError:
            continue
        if b"--type=renderer" in cmd and b"--extension-process" not in cmd and b"--top-chrome-webui" not in cmd:
            out.append(p)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--duration", type=float, default=3600)
    ap.add_argument("--sample", type=float, default=60)
    ap.add_argument("--rate", type=float, default=1000)
    ap.add_argument("--out", help="write the samples as JSON here")
    args = ap.parse_args()

    work = tempfile.mkdtemp(prefix="rkg_console_soak_")
    server = Rkgd("--no-robot", workdir=work)
    leaves = [{"type": "Sleep", "name": f"n{i}", "params": {"sleepMs": 20}} for i in range(48)]
    task = {"id": "soak", "tickRate": args.rate,
            "tree": {"type": "Repeat", "name": "loop", "params": {"numCycles": max(1, round(args.duration / 0.96)) + 20},
                     "children": [{"type": "Sequence", "name": "root", "children": leaves}]}}
    r = server.request("POST", "/tasks", json.dumps(task), {"Content-Type": "application/json"})
    assert r.status == 201, r.text

    options = Options()
    options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1400,1000", "--enable-precise-memory-info", "--no-first-run",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                f"--user-data-dir={os.path.join(work, 'chromium')}"):
        options.add_argument(arg)
    service = Service(shutil.which("chromedriver") or "/usr/bin/chromedriver")
    driver = webdriver.Chrome(service=service, options=options)
    samples = []
    try:
        driver.get(server.url("/ui/tasks/soak"))
        time.sleep(5)
        probe = ("return {heap: performance.memory.usedJSHeapSize, dom: document.getElementsByTagName('*').length,"
                 " stats: Object.assign({}, window.rkgStats), state: document.getElementById('state')?.textContent};")
        last = driver.execute_script(probe)
        t_last = t0 = time.monotonic()
        print(f"load average at start: {os.getloadavg()}", flush=True)
        print(f"{'t/s':>5} {'rkgd MiB':>8} {'anon MiB':>9} {'tab MiB':>7} {'heap MB':>7} {'DOM':>5} {'redraw/s':>8} "
              f"{'reads/s':>7} {'SSE/s':>6} {'read ms':>7} {'lag ticks':>9} {'load1':>5}  state", flush=True)
        while time.monotonic() - t0 < args.duration:
            time.sleep(max(0.0, args.sample - (time.monotonic() - t_last)))
            now = driver.execute_script(probe)
            dt = time.monotonic() - t_last
            s, p = now["stats"], last["stats"]
            tabs = [(rss_kib(q) or 0) for q in renderers(service.process.pid)]
            sample = {
                "t": round(time.monotonic() - t0), "rkgd_kib": rss_kib(server.proc.pid),
                "rkgd_anon_kib": rss_kib(server.proc.pid, "RssAnon"), "tab_kib": max(tabs, default=0),
                "heap": now["heap"], "dom": now["dom"], "redraws_s": (s["redraws"] - p["redraws"]) / dt,
                "reads_s": (s["polls"] - p["polls"]) / dt, "sse_s": (s["sseEvents"] - p["sseEvents"]) / dt,
                "read_ms": s["lastPollMs"], "lag_ticks": s.get("tick", 0) - s.get("polledUpTo", 0),
                "load1": os.getloadavg()[0], "state": now["state"],
            }
            samples.append(sample)
            print(f"{sample['t']:5d} {sample['rkgd_kib'] / 1024:8.1f} {sample['rkgd_anon_kib'] / 1024:9.1f} {sample['tab_kib'] / 1024:7.1f} "
                  f"{sample['heap'] / 1e6:7.2f} {sample['dom']:5d} {sample['redraws_s']:8.1f} {sample['reads_s']:7.1f} "
                  f"{sample['sse_s']:6.0f} {sample['read_ms']:7} {sample['lag_ticks']:9} {sample['load1']:5.1f}  {sample['state']}",
                  flush=True)
            last, t_last = now, time.monotonic()
            if now["state"] != "Executing":
                break
    finally:
        driver.quit()
        server.close()
        shutil.rmtree(work, ignore_errors=True)
    if args.out:
        with open(args.out, "w") as f:
            json.dump(samples, f, indent=1)
    flat = True
    for key, name in (("rkgd_kib", "rkgd"), ("rkgd_anon_kib", "rkgd anonymous"), ("tab_kib", "tab")):
        values = [x[key] for x in samples if x[key]]
        if len(values) < 2:
            continue
        base = values[0]
        lo, hi = min(values[1:]), max(values[1:])
        ok = lo >= 0.9 * base and hi <= 1.1 * base
        flat = flat and ok
        print(f"{name}: first sample {base / 1024:.1f} MiB, then {lo / 1024:.1f}..{hi / 1024:.1f} MiB "
              f"({100 * (hi - base) / base:+.1f}% at most): {'flat within 10%' if ok else 'NOT flat'}")
    return 0 if flat else 1


if __name__ == "__main__":
    sys.exit(main())
