#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Starts a private Virtuoso the way the shared kit's run_virtuoso.py does (same ini, same bulk
load of history.nq), prints `READY <sparql-url> <pid>` and keeps it up until stdin closes or
SIGTERM, then shuts it down through isql and removes its database.

  virtuoso_up.py --kit ../shared/bench --data /tmp/bench-data/tasks-1000 [--http-threads 40]

--http-threads raises [HTTPServer] ServerThreads, MaxClientConnections and MaxKeepAlives
(the kit's ini has 10 each: more concurrent clients than that queue inside Virtuoso).
"""
import argparse
import os
import shutil
import signal
import subprocess
import sys
import time
import urllib.request


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--kit", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--sql-port", type=int, default=21121)
    ap.add_argument("--http-port", type=int, default=28900)
    ap.add_argument("--buffers", type=int, default=340000)
    ap.add_argument("--http-threads", type=int, default=10)
    args = ap.parse_args()
    sys.path.insert(0, os.path.abspath(args.kit))
    import bench_common as bc  # noqa: E402
    import run_virtuoso as rv  # noqa: E402

    man = bc.load_manifest(args.data)
    work = "/tmp/rkg-http-bench-virt-%d" % man["tasks"]
    for p in (args.sql_port, args.http_port):
        if not rv.port_free(p):
            sys.exit("port %d on 127.0.0.1 is busy" % p)
    shutil.rmtree(work, ignore_errors=True)
    for d in ("db", "vsp", "load"):
        os.makedirs(os.path.join(work, d))
    ini = rv.INI.format(w=work, sql_port=args.sql_port, http_port=args.http_port,
                        buffers=args.buffers, dirty=args.buffers * 3 // 4)
    n = args.http_threads
    ini = (ini.replace("MaxClientConnections = 10\nDavRoot", "MaxClientConnections = %d\nDavRoot" % n)
              .replace("ServerThreads = 10", "ServerThreads = %d" % n)
              .replace("MaxKeepAlives = 10", "MaxKeepAlives = %d" % n))
    ini_path = os.path.join(work, "virtuoso.ini")
    with open(ini_path, "w") as f:
        f.write(ini)
    rv.split_file(man["nq"], os.path.join(work, "load"), 8)
    log = open(os.path.join(work, "stdout.txt"), "w")
    proc = subprocess.Popen([rv.VIRTUOSO, "+foreground", "+configfile", ini_path],
                            cwd=os.path.join(work, "db"), stdout=log, stderr=subprocess.STDOUT)
    url = "http://127.0.0.1:%d/sparql" % args.http_port
    def on_term(*_):
        raise SystemExit(0)
    signal.signal(signal.SIGTERM, on_term)
    try:
        t0 = time.time()
        while True:
            if proc.poll() is not None:
                sys.exit("virtuoso-t exited early; see %s/db/virtuoso.log" % work)
            try:
                urllib.request.urlopen(url + "?query=ASK%7B%7D", timeout=2).read()
                break
            except Exception:  # noqa: BLE001
                if time.time() - t0 > 180:
                    sys.exit("virtuoso did not come up in 180 s")
                time.sleep(0.5)
        rv.isql(args.sql_port, 'GRANT SPARQL_UPDATE TO "SPARQL";\n')
        rv.isql(args.sql_port, "ld_dir('%s', '*.nq', 'http://example.org/default');\n"
                % os.path.join(work, "load"))
        loaders = [subprocess.Popen([rv.ISQL, "127.0.0.1:%d" % args.sql_port, "dba", "dba",
                                     "VERBOSE=OFF", "BANNER=OFF", "PROMPT=OFF", "ECHO=OFF",
                                     "ERRORS=STDOUT", "EXEC=rdf_loader_run();"],
                                    stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT)
                   for _ in range(2)]
        for p in loaders:
            p.wait()
        rv.isql(args.sql_port, "checkpoint;\n")
        print("READY %s %d" % (url, proc.pid), flush=True)
        while sys.stdin.readline():
            pass
    finally:
        try:
            rv.isql(args.sql_port, "shutdown;\n", timeout=300)
        except Exception:  # noqa: BLE001  (isql loses the connection during shutdown)
            pass
        try:
            proc.wait(timeout=300)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        log.close()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
