#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Issue 20's idle-socket probe: how fast a new client's `ASK {}` and `/health` are answered
while many other connections sit idle. Starts its own rkgd on a temporary store, then for each
load (none; N silent sockets; N sockets with an unfinished request head; N keep-alive sockets
after one request each) times REQUESTS requests, each on a new connection, and prints
median / p99 / max in milliseconds as a markdown table.

    python3 tests/bench/server/idle_socket_probe.py                 # 1,000 sockets
    IDLE=3000 REQUESTS=500 python3 tests/bench/server/idle_socket_probe.py

Settings: IDLE (sockets per load, default 1000), REQUESTS (default 200), RKGD (default
build/server/rkgd), RKGD_ARGS (more rkgd flags; the probe adds --max-connections-per-client 0,
since every socket comes from 127.0.0.1: set it here to see the cap at work instead).
"""
import os
import resource
import shlex
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.parse

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
IDLE = int(os.environ.get("IDLE", "1000"))
REQUESTS = int(os.environ.get("REQUESTS", "200"))
RKGD = os.environ.get("RKGD", os.path.join(ROOT, "build", "server", "rkgd"))
ASK = ("GET /sparql?" + urllib.parse.urlencode({"query": "ASK {}"}) + " HTTP/1.1\r\n"
       "Host: 127.0.0.1\r\nAccept: application/sparql-results+json\r\n\r\n").encode()
HEALTH = b"GET /health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def one(port, raw):
    """Seconds from connect to the whole response (Content-Length bodies)."""
    start = time.perf_counter()
    with socket.create_connection(("127.0.0.1", port), timeout=30) as s:
        s.sendall(raw)
        data = b""
        while b"\r\n\r\n" not in data:
            data += s.recv(65536)
        head, _, body = data.partition(b"\r\n\r\n")
        length = next(int(l.split(b":")[1]) for l in head.split(b"\r\n")
                      if l.lower().startswith(b"content-length:"))
        while len(body) < length:
            body += s.recv(65536)
        assert head.startswith(b"HTTP/1.1 200"), head
    return time.perf_counter() - start


def figures(port, raw):
    """Median, p99 and max in ms, or a note when a request got no answer within 30 s."""
    t = []
    for _ in range(REQUESTS):
        try:
            t.append(one(port, raw) * 1000)
        except (socket.timeout, TimeoutError):
            return f"no answer within 30 s (after {len(t)} answered)"
    t.sort()
    return (f"{statistics.median(t):.2f} / {t[min(len(t) - 1, int(len(t) * 0.99))]:.2f} / "
            f"{t[-1]:.2f}")


def main():
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    resource.setrlimit(resource.RLIMIT_NOFILE, (min(hard, max(soft, IDLE * 2 + 100)), hard))
    work = tempfile.mkdtemp(prefix="rkg_idle_probe_")
    port = free_port()
    args = [RKGD, "--db", os.path.join(work, "store.db"), "--port", str(port), "--no-robot",
            "--no-kb", "--max-connections-per-client", "0"] + shlex.split(os.environ.get("RKGD_ARGS", ""))
    log = open(os.path.join(work, "rkgd.log"), "wb")
    proc = subprocess.Popen(args, stdout=log, stderr=log)
    try:
        deadline = time.time() + 30
        while True:
            try:
                one(port, HEALTH)
                break
            except OSError:
                if time.time() > deadline or proc.poll() is not None:
                    sys.exit("rkgd did not start: see " + log.name)
                time.sleep(0.1)
        loads = [("none", lambda: []),
                 (f"{IDLE} silent sockets", lambda: open_sockets(port, IDLE, b"")),
                 (f"{IDLE} unfinished heads",
                  lambda: open_sockets(port, IDLE, b"GET /health HTTP/1.1\r\nHost: x\r\nX-Slow: ")),
                 (f"{IDLE} keep-alive after a request", lambda: keep_alive(port, IDLE))]
        print(f"rkgd {' '.join(args[1:])}\n{REQUESTS} requests per cell, each on a new connection\n")
        print("| other connections | ASK {} median / p99 / max ms | /health median / p99 / max ms |")
        print("|---|---|---|")
        for name, make in loads:
            socks = make()
            time.sleep(0.5)
            ask = figures(port, ASK)
            health = figures(port, HEALTH)
            print(f"| {name} | {ask} | {health} |", flush=True)
            for s in socks:
                s.close()
            time.sleep(0.5)
        rss = next(l for l in open(f"/proc/{proc.pid}/status") if l.startswith("VmRSS"))
        print(f"\nrkgd {rss.strip()} at the end")
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def open_sockets(port, n, first):
    socks = []
    for _ in range(n):
        s = socket.create_connection(("127.0.0.1", port), timeout=30)
        if first:
            s.sendall(first)
        socks.append(s)
    return socks


def keep_alive(port, n):
    socks = open_sockets(port, n, HEALTH)
    for s in socks:
        data = b""
        while not data.endswith(b"}"):
            data += s.recv(65536)
    return socks


if __name__ == "__main__":
    main()
