#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Issue 20's soak benchmark: rkgd under an hour of mixed load, sampled every minute.

Starts its own rkgd (no robot, no knowledge base) on a fresh store under a temporary folder
and runs, all at once, for DURATION seconds:
  - QUERY_CLIENTS SPARQL clients (keep-alive), each: one query of a mix (ASK, a selective
    read of the writers' graph, reads of the live task history, a count over the GSP graphs),
    then a pause of THINK seconds;
  - WRITERS writers, each: one 12-triple INSERT DATA transaction, then a pause of
    WRITE_PAUSE seconds; every acknowledged transaction is checked for at the end;
  - a task ticking at 1 kHz (the executor bench's 50-node tree: Repeat > Sequence of 48
    Sleep leaves of 20 ms), resubmitted when it ends;
  - a Graph Store client: PUT of a 500-triple Turtle graph (ten graphs in turn) every
    GSP_PAUSE seconds, and a GET of it back;
  - IDLE sockets that connect and send nothing (reopened when rkgd's idle timeout closes
    them) and SLOW sockets that send a request head one byte a second (rkgd answers 408
    after its header timeout; reopened).
Every SAMPLE seconds it records rkgd's RSS, open file descriptors and threads (from /proc),
the store's size, and the p50/p99 latency and counts of the window's queries. At the end it
asserts: no errors (every query, write and upload answered 2xx; every slow socket 408),
every acknowledged write present, and rkgd's own memory (RssAnon) flat within
--rss-tolerance (10%) after --warmup seconds (max / min of the samples after it); VmRSS,
which adds the pages of the memory-mapped store file, is reported beside it. The curve is printed as a table and written as
JSON (--out). Exit status 0 when every assertion holds.

    python3 tests/bench/soak/soak.py                       # one hour
    python3 tests/bench/soak/soak.py --duration 120 --warmup 30 --sample 10
    python3 tests/bench/soak/soak.py --rkgd build/server/rkgd --port 18999 --out soak.json

Nothing here is a timed assertion: latency is reported, not judged.
"""
import argparse
import http.client
import json
import os
import random
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
from datetime import datetime, timedelta, timezone

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

P = ("PREFIX sem: <http://semanticweb.cs.vu.nl/2009/11/sem/>\n"
     "PREFIX kgs: <https://w3id.org/rkg/kgs#>\nPREFIX revt: <https://w3id.org/rkg/revt#>\n"
     "PREFIX xsd: <http://www.w3.org/2001/XMLSchema#>\nPREFIX ex: <http://example.org/soak/>\n")
WRITER_GRAPH = "http://example.org/soak/writes"


def parse_args():
    a = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    a.add_argument("--duration", type=float, default=float(os.environ.get("DURATION", 3600)))
    a.add_argument("--warmup", type=float, default=None,
                   help="seconds before RSS must be flat (default: 10%% of the run, at least 30)")
    a.add_argument("--sample", type=float, default=60.0)
    a.add_argument("--query-clients", type=int, default=32)
    a.add_argument("--think", type=float, default=0.1, help="pause after each query, s")
    a.add_argument("--writers", type=int, default=2)
    a.add_argument("--write-pause", type=float, default=0.02)
    a.add_argument("--tick-rate", type=float, default=1000.0)
    a.add_argument("--task-seconds", type=float, default=None,
                   help="length of each task (default: one task for the whole run)")
    a.add_argument("--prune-every", type=float, default=0,
                   help="POST /admin/prune?retention=RETENTION this often, s (0: never)")
    a.add_argument("--retention", default="tasks:1")
    a.add_argument("--gsp-pause", type=float, default=2.0)
    a.add_argument("--idle", type=int, default=200)
    a.add_argument("--slow", type=int, default=10)
    a.add_argument("--rss-tolerance", type=float, default=0.10)
    a.add_argument("--max-store-gib", type=float, default=16.0,
                   help="stop (a failure) when the store and its log pass this on disk")
    a.add_argument("--assert-vmrss", action="store_true",
                   help="assert VmRSS flat too (it includes the mapped store's pages)")
    a.add_argument("--rkgd", default=os.environ.get("RKGD", os.path.join(ROOT, "build", "server", "rkgd")))
    a.add_argument("--rkgd-args", default="", help="more rkgd flags")
    a.add_argument("--port", type=int, default=0, help="default: a free one")
    a.add_argument("--dir", default=None, help="store folder (default: a new one under /tmp, removed)")
    a.add_argument("--out", default=None, help="write the samples and summary as JSON here")
    args = a.parse_args()
    if args.warmup is None:
        args.warmup = max(30.0, 0.1 * args.duration)
    return args


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Stats:
    def __init__(self):
        self.lock = threading.Lock()
        self.window = []  # query latencies (s) since the last sample
        self.all = []
        self.counts = {"queries": 0, "writes": 0, "gsp": 0, "slow_408": 0, "idle_reopened": 0,
                       "tasks": 0}
        self.errors = []

    def count(self, what, n=1):
        with self.lock:
            self.counts[what] += n

    def error(self, what):
        with self.lock:
            self.errors.append(f"{time.strftime('%H:%M:%S')} {what}")
            if len(self.errors) <= 5:
                print("error:", what, file=sys.stderr, flush=True)

    def latency(self, seconds):
        with self.lock:
            self.window.append(seconds)
            self.counts["queries"] += 1

    def take_window(self):
        with self.lock:
            w, self.window = self.window, []
            self.all.extend(w)
            return w


def quantile(xs, f):
    if not xs:
        return 0.0
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(f * len(xs)))]


class Client:
    """One keep-alive HTTP connection that reconnects after a failure."""

    def __init__(self, port):
        self.port = port
        self.c = None

    def call(self, method, path, body=None, headers=None):
        for attempt in range(2):
            if self.c is None:
                self.c = http.client.HTTPConnection("127.0.0.1", self.port, timeout=120)
            try:
                self.c.request(method, path, body, headers or {})
                r = self.c.getresponse()
                data = r.read()
                if r.getheader("Connection", "").lower() == "close":
                    self.c.close()
                    self.c = None
                return r.status, data
            except (http.client.HTTPException, OSError) as e:
                if not isinstance(e, (http.client.RemoteDisconnected, BrokenPipeError,
                                      ConnectionResetError)):
                    self.c.close()
                    self.c = None
                    raise
                # rkgd closed a keep-alive connection (idle timeout, request cap) before this
                # request reached it: a new connection, once.
                self.c.close()
                self.c = None
                if attempt == 1:
                    raise
        raise AssertionError("unreachable")


def proc_figures(pid):
    """VmRSS, RssAnon (KiB), open descriptors, threads."""
    f = {}
    with open(f"/proc/{pid}/status") as st:
        for line in st:
            k, _, v = line.partition(":")
            f[k] = v.split()[0] if v.split() else "0"
    fds = len(os.listdir(f"/proc/{pid}/fd"))
    return int(f.get("VmRSS", 0)), int(f.get("RssAnon", 0)), fds, int(f.get("Threads", 0))


def file_bytes(path):
    return os.path.getsize(path) if os.path.exists(path) else 0


def main():
    args = parse_args()
    if not os.access(args.rkgd, os.X_OK):
        sys.exit(f"no rkgd at {args.rkgd} (build it, or --rkgd PATH)")
    work = args.dir or tempfile.mkdtemp(prefix="rkg_soak_")
    os.makedirs(work, exist_ok=True)
    db = os.path.join(work, "soak.db")
    port = args.port or free_port()
    log = open(os.path.join(work, "rkgd.log"), "ab")
    cmd = [args.rkgd, "--db", db, "--port", str(port), "--no-robot", "--no-kb", "--log-level", "warn",
           "--max-concurrent-queries", str(max(16, 2 * args.query_clients)),
           "--max-connections-per-client", "0"] + args.rkgd_args.split()
    proc = subprocess.Popen(cmd, stdout=log, stderr=log)

    def interrupted(signum, frame):
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, interrupted)
    stats = Stats()
    stop = threading.Event()
    try:
        boot = Client(port)
        for _ in range(300):
            try:
                if boot.call("GET", "/health")[0] == 200:
                    break
            except OSError:
                boot.c = None
            if proc.poll() is not None:
                sys.exit("rkgd exited at start")
            time.sleep(0.1)
        else:
            sys.exit("rkgd did not answer /health")
        run(args, port, proc, db, stats, stop)
        return report(args, port, proc, db, stats)
    finally:
        stop.set()
        cancel_task(port)
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                proc.kill()
        log.close()
        if proc.returncode not in (0, None, -15):
            print(f"rkgd exit status {proc.returncode}; log in {work}", file=sys.stderr)
        elif args.dir is None:
            shutil.rmtree(work, ignore_errors=True)


acked = []  # (writer, n) of every acknowledged write
acked_lock = threading.Lock()
task_ids = []


def writer(port, k, args, stats, stop):
    c = Client(port)
    n = 0
    while not stop.is_set():
        triples = " ".join(f"ex:w{k}_{n} ex:p{j} \"{k} {n} {j}\" ." for j in range(12))
        body = P + f"INSERT DATA {{ GRAPH <{WRITER_GRAPH}> {{ {triples} }} }}"
        try:
            status, data = c.call("POST", "/sparql", body, {"Content-Type": "application/sparql-update"})
            if status // 100 == 2:
                with acked_lock:
                    acked.append((k, n))
                stats.count("writes")
            else:
                stats.error(f"write {status}: {data[:200]!r}")
        except (OSError, http.client.HTTPException) as e:
            stats.error(f"write: {e}")
        n += 1
        stop.wait(args.write_pause)


def queries(task, tick):
    g = f"GRAPH <https://w3id.org/rkg/graph/history/{task}> "
    with acked_lock:
        k, n = random.choice(acked) if acked else (0, 0)
    return [
        "ASK {}",
        P + f"SELECT ?p ?o WHERE {{ GRAPH <{WRITER_GRAPH}> {{ ex:w{k}_{n} ?p ?o }} }}",
        # One tick's event of the live task's root (its IRI names the tick), and the events
        # of one tick by index: selective reads of the history while it is written.
        P + "SELECT ?p ?o WHERE { " + g + f"{{ revt:{task}_root_t{tick} ?p ?o }} }}",
        P + "SELECT ?e ?s WHERE { " + g + f"{{ ?e kgs:tickIndex {tick} ; kgs:hasStatus ?s }} }}",
        P + "SELECT (COUNT(*) AS ?n) WHERE { GRAPH <http://example.org/soak/gsp/3> { ?s ?p ?o } }",
    ]


def query_client(port, k, args, stats, stop):
    c = Client(port)
    i = k
    while not stop.is_set():
        task, started = task_ids[-1] if task_ids else ("none", time.time())
        # A tick from the task's first 80% so far (ticks lag the wall clock under load).
        tick = random.randint(0, max(0, int(0.8 * (time.time() - started) * args.tick_rate)))
        q = queries(task, tick)[i % 5]
        i += 1
        t0 = time.perf_counter()
        try:
            status, data = c.call("POST", "/sparql", urllib.parse.urlencode({"query": q}),
                                  {"Content-Type": "application/x-www-form-urlencoded",
                                   "Accept": "text/csv" if "ASK" not in q else "application/sparql-results+json"})
            if status != 200:
                stats.error(f"query {status}: {data[:200]!r}")
        except (OSError, http.client.HTTPException) as e:
            stats.error(f"query: {e}")
        stats.latency(time.perf_counter() - t0)
        stop.wait(args.think)


def gsp_client(port, args, stats, stop):
    c = Client(port)
    n = 0
    while not stop.is_set():
        graph = f"http://example.org/soak/gsp/{n % 10}"
        ttl = "@prefix ex: <http://example.org/soak/> .\n" + "\n".join(
            f"ex:g{n}_{i} ex:value {i} ; ex:label \"upload {n} triple {i}\" ." for i in range(250))
        path = "/data?" + urllib.parse.urlencode({"graph": graph})
        try:
            status, data = c.call("PUT", path, ttl, {"Content-Type": "text/turtle"})
            if status // 100 != 2:
                stats.error(f"gsp put {status}: {data[:200]!r}")
            else:
                status, data = c.call("GET", path, None, {"Accept": "application/n-triples"})
                lines = [l for l in data.decode().splitlines() if l.strip()]
                if status != 200 or len(lines) != 500:
                    stats.error(f"gsp get {status}: {len(lines)} triples, expected 500")
                else:
                    stats.count("gsp")
        except (OSError, http.client.HTTPException) as e:
            stats.error(f"gsp: {e}")
        n += 1
        stop.wait(args.gsp_pause)


def task_runner(port, args, stats, stop):
    c = Client(port)
    leaves = [{"type": "Sleep", "name": f"n{i}", "params": {"sleepMs": 20}} for i in range(48)]
    cycles = max(1, round(((args.task_seconds or args.duration + 60)) / (48 * 20 / 1000)))
    while not stop.is_set():
        tid = f"soak{len(task_ids)}"
        task = {"id": tid, "actor": "robot_1", "place": "table", "tickRate": args.tick_rate,
                "tree": {"type": "Repeat", "name": "loop", "params": {"numCycles": cycles},
                         "children": [{"type": "Sequence", "name": "root", "children": leaves}]}}
        try:
            status, data = c.call("POST", "/tasks", json.dumps(task), {"Content-Type": "application/json"})
            if status != 201:
                stats.error(f"task submit {status}: {data[:200]!r}")
                stop.wait(5)
                continue
            task_ids.append((tid, time.time()))
            stats.count("tasks")
            state = "Queued"
            while not stop.is_set() and state in ("Queued", "Executing"):
                stop.wait(1.0)
                status, data = c.call("GET", f"/tasks/{tid}")
                state = json.loads(data).get("state", "?") if status == 200 else f"HTTP {status}"
            if not stop.is_set() and state != "Succeeded":
                stats.error(f"task {tid} ended {state}")
        except (OSError, ValueError, http.client.HTTPException) as e:
            stats.error(f"task: {e}")
            stop.wait(1.0)


def idle_sockets(port, args, stats, stop):
    socks = []
    while not stop.is_set():
        alive = []
        for s in socks:  # rkgd closes them after its keep-alive timeout: reopen
            try:
                s.setblocking(False)
                if s.recv(1) == b"":
                    s.close()
                    stats.count("idle_reopened")
                    continue
            except BlockingIOError:
                pass
            except OSError:
                s.close()
                stats.count("idle_reopened")
                continue
            alive.append(s)
        socks = alive
        while len(socks) < args.idle:
            try:
                socks.append(socket.create_connection(("127.0.0.1", port), timeout=5))
            except OSError as e:
                stats.error(f"idle connect: {e}")
                break
        stop.wait(1.0)
    for s in socks:
        s.close()


def slow_socket(port, args, stats, stop):
    head = b"GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + b"s" * 100 + b"\r\n\r\n"
    while not stop.is_set():
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=60) as s:
                answer = b""
                for ch in head:
                    if stop.wait(1.0):
                        return
                    try:
                        s.sendall(bytes([ch]))
                    except OSError:
                        break  # rkgd answered and closed
                    s.setblocking(False)
                    try:
                        answer += s.recv(4096)
                    except BlockingIOError:
                        pass
                    s.setblocking(True)
                    if answer:
                        break
                s.settimeout(30)
                while b"\r\n\r\n" not in answer:
                    chunk = s.recv(4096)
                    if not chunk:
                        break
                    answer += chunk
                if answer.startswith(b"HTTP/1.1 408"):
                    stats.count("slow_408")
                else:
                    stats.error(f"slow socket got {answer[:60]!r}")
        except OSError as e:
            stats.error(f"slow socket: {e}")
            stop.wait(1.0)


samples = []
prunes = []  # the reports of POST /admin/prune


def pruner(port, args, stats, stop):
    c = Client(port)
    while not stop.wait(args.prune_every):
        try:
            status, data = c.call("POST", "/admin/prune?" + urllib.parse.urlencode({"retention": args.retention}))
            if status != 200:
                stats.error(f"prune {status}: {data[:200]!r}")
                continue
            r = json.loads(data)
            prunes.append({"t": time.time(), "graphs": len(r["graphs"]), "quads": r["quads"],
                           "longestStepMs": r["longestStepMs"], "longestRunMs": r["longestRunMs"],
                           "seconds": r["seconds"], "freePages": r["freePages"]})
            print(f"  prune: {len(r['graphs'])} graphs, {r['quads']} quads in {r['seconds']:.1f} s, longest step "
                  f"{r['longestStepMs']:.1f} ms (run {r['longestRunMs']:.1f} ms), {r['freePages']} free pages",
                  flush=True)
        except (OSError, ValueError, http.client.HTTPException) as e:
            stats.error(f"prune: {e}")


def cancel_task(port):
    """Ends the ticking (rkgd's shutdown would wait for the task)."""
    if task_ids:
        try:
            Client(port).call("POST", f"/tasks/{task_ids[-1][0]}/cancel")
        except (OSError, http.client.HTTPException):
            pass


def run(args, port, proc, db, stats, stop):
    threads = [threading.Thread(target=task_runner, args=(port, args, stats, stop))]
    threads += [threading.Thread(target=writer, args=(port, k, args, stats, stop)) for k in range(args.writers)]
    threads += [threading.Thread(target=query_client, args=(port, k, args, stats, stop))
                for k in range(args.query_clients)]
    threads += [threading.Thread(target=gsp_client, args=(port, args, stats, stop)),
                threading.Thread(target=idle_sockets, args=(port, args, stats, stop))]
    threads += [threading.Thread(target=slow_socket, args=(port, args, stats, stop)) for _ in range(args.slow)]
    if args.prune_every > 0:
        threads.append(threading.Thread(target=pruner, args=(port, args, stats, stop)))
    for t in threads:
        t.daemon = True
        t.start()
    start = time.time()
    print(f"soak: rkgd pid {proc.pid} port {port}, {args.duration:.0f} s, {args.query_clients} query clients "
          f"(think {args.think * 1e3:.0f} ms), {args.writers} writers (12 triples, pause "
          f"{args.write_pause * 1e3:.0f} ms), a {args.tick_rate:.0f} Hz task, GSP every {args.gsp_pause} s, "
          f"{args.idle} idle + {args.slow} slow sockets; sample every {args.sample:.0f} s", flush=True)
    print("   t/s  RSS/MiB  anon/MiB  fds  thr  db/MiB  wal/MiB  queries  q/s   p50/ms   p99/ms  writes  gsp"
          "  errors  load",
          flush=True)
    last = {"writes": 0, "gsp": 0}
    next_at = start + args.sample
    while True:
        end = start + args.duration
        while time.time() < min(next_at, end):  # short sleeps: signals are handled between them
            time.sleep(min(1.0, max(0.0, min(next_at, end) - time.time())))
        if proc.poll() is not None:
            stats.error(f"rkgd exited with {proc.returncode}")
            break
        now = time.time()
        w = stats.take_window()
        rss, anon, fds, nthreads = proc_figures(proc.pid)
        with stats.lock:
            counts = dict(stats.counts)
            errors = len(stats.errors)
        window = now - (samples[-1]["t"] + start if samples else start)
        s = {"t": round(now - start, 1), "rss_kib": rss, "rss_anon_kib": anon, "fds": fds,
             "threads": nthreads, "db_bytes": file_bytes(db), "wal_bytes": file_bytes(db + "-wal"), "queries": len(w), "qps": len(w) / max(window, 1e-9),
             "p50_ms": quantile(w, 0.5) * 1e3, "p99_ms": quantile(w, 0.99) * 1e3,
             "writes": counts["writes"] - last["writes"], "gsp": counts["gsp"] - last["gsp"],
             "errors": errors, "load": os.getloadavg()[0]}
        last = counts
        samples.append(s)
        print(f"{s['t']:6.0f}  {rss / 1024:7.1f}  {anon / 1024:8.1f}  {fds:3d}  {nthreads:3d}  "
              f"{s['db_bytes'] / 2**20:6.0f}  {s['wal_bytes'] / 2**20:7.0f}  "
              f"{len(w):7d}  {s['qps']:4.0f}  {s['p50_ms']:7.2f}  {s['p99_ms']:7.2f}  {s['writes']:6d}  "
              f"{s['gsp']:3d}  {errors:6d}  {s['load']:4.1f}", flush=True)
        if (s["db_bytes"] + s["wal_bytes"]) / 2**30 > args.max_store_gib:
            stats.error(f"the store and its write-ahead log passed --max-store-gib {args.max_store_gib:g}"
                        f" ({s['db_bytes'] / 2**30:.1f} + {s['wal_bytes'] / 2**30:.1f} GiB): stopped")
            break
        if now >= end - 0.5:
            break
        next_at += args.sample
    stop.set()
    cancel_task(port)
    for t in threads:
        t.join(timeout=90)


def report(args, port, proc, db, stats):
    failures = list(stats.errors)
    alive = proc.poll() is None
    # Every acknowledged write is there (each wrote 12 triples with its own subject).
    missing = None
    if alive:
        c = Client(port)
        stored = None
        for _ in range(5):  # the count itself may miss its deadline on a loaded machine
            status, data = c.call("POST", "/sparql", urllib.parse.urlencode({
                "query": f"SELECT (COUNT(*) AS ?n) WHERE {{ GRAPH <{WRITER_GRAPH}> {{ ?s ?p ?o }} }}"}),
                {"Content-Type": "application/x-www-form-urlencoded", "Accept": "text/csv"})
            if status == 200:
                stored = int(data.decode().split()[-1])
                break
            time.sleep(5)
        if stored is None:
            failures.append(f"the count of acknowledged writes failed: {status} {data[:100]!r}")
        else:
            missing = 12 * len(acked) - stored
            if missing != 0:
                failures.append(f"acknowledged writes: {12 * len(acked)} triples acknowledged, {stored} stored")
    else:
        failures.append("rkgd is not running at the end")
    after = [s for s in samples if s["t"] >= args.warmup]
    ratios = {}
    if after:
        # RssAnon is rkgd's own memory (heap, stacks, SQLite's page caches): a leak shows
        # there. VmRSS adds file pages: the store is mapped (SQLite mmap_size, 256 MiB), so it
        # rises with the pages queries touch as the store grows, and the kernel may drop
        # them; it is reported, and asserted only with --assert-vmrss.
        for key in ("rss_anon_kib", "rss_kib"):
            lo, hi = min(s[key] for s in after), max(s[key] for s in after)
            ratios[key] = hi / lo
            if hi / lo > 1 + args.rss_tolerance and (key == "rss_anon_kib" or args.assert_vmrss):
                failures.append(f"{key} not flat after {args.warmup:.0f} s: {lo / 1024:.1f}..{hi / 1024:.1f}"
                                f" MiB ({(hi / lo - 1) * 100:.1f}% > {args.rss_tolerance * 100:.0f}%)")
    else:
        failures.append("no sample after the warm-up")
    if stats.counts["slow_408"] == 0 and args.slow > 0 and args.duration > 30:
        failures.append("no slow socket got its 408")
    lat = stats.all
    summary = {"duration_s": args.duration, "warmup_s": args.warmup, "counts": stats.counts,
               "errors": len(stats.errors), "first_errors": stats.errors[:20],
               "acknowledged_writes": len(acked), "missing_triples": missing,
               "max_over_min_after_warmup": ratios,
               "query_p50_ms": quantile(lat, 0.5) * 1e3, "query_p99_ms": quantile(lat, 0.99) * 1e3,
               "prunes": prunes,
               "longest_prune_step_ms": max((p["longestStepMs"] for p in prunes), default=None),
               "failures": failures}
    print(json.dumps(summary, indent=1))
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"args": vars(args), "samples": samples, "summary": summary}, f, indent=1)
    print("soak:", "PASS" if not failures else "FAIL: " + "; ".join(failures[:5]), flush=True)
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
