# SPDX-License-Identifier: MIT
"""Crash safety (issue 20): rkgd is killed with SIGKILL while writers send acknowledged writes
(SPARQL INSERT DATA, Graph Store POST, DROP GRAPH) and readers query, CYCLES times on one
store. After every kill `rkg stats --check` passes and, after the restart, every acknowledged
write is there (an acknowledged DROP stays dropped), every write that was in flight is all or
nothing, and no reader ever saw part of a transaction. RKG_CRASH_CYCLES sets the cycles."""
import http.client
import json
import os
import random
import signal
import subprocess
import sys
import threading
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "http"))
from rkgd_harness import Rkgd  # noqa: E402

CYCLES = int(os.environ.get("RKG_CRASH_CYCLES", "12"))
TRIPLES = 12  # per write: a reader that sees a graph with fewer saw half a transaction
# The test's own graphs (rkgd also keeps its schema graph).
GRAPHS = ("SELECT ?g (COUNT(*) AS ?n) WHERE { GRAPH ?g { ?s ?p ?o } "
          "FILTER(STRSTARTS(STR(?g), 'http://example.org/w')) } GROUP BY ?g")
JSON = "application/sparql-results+json"


def graph_body(g, turtle):
    if turtle:
        return "\n".join(f"<{g}/s{t}> <http://example.org/p> {t} ." for t in range(TRIPLES))
    return " ".join(f"<{g}/s{t}> <http://example.org/p> {t} ." for t in range(TRIPLES))


class Ledger:
    """What the clients were told: graphs acknowledged as written or dropped, and the
    requests that were in flight when rkgd died (either outcome is allowed for those)."""

    def __init__(self):
        self.lock = threading.Lock()
        self.present = set()
        self.dropped = set()
        self.in_flight = set()
        self.busy = set()  # graphs a writer is dropping right now (a reader may miss them)
        self.acks = 0

    def snapshot(self):
        with self.lock:
            return set(self.present)


class CrashSafety(unittest.TestCase):
    def setUp(self):
        self.rng = random.Random(20)
        self.ledger = Ledger()
        self.failures = []
        self.reads = 0
        self.killing = threading.Event()  # set just before each SIGKILL

    def fail_later(self, msg):
        self.failures.append(msg)

    def thread(self, fn, *args):
        def run():
            try:
                fn(*args)
            except Exception as e:  # a harness bug must fail the test, not vanish with a thread
                self.fail_later(f"{fn.__name__}: {e!r}")
        return threading.Thread(target=run)

    def writer(self, server, stop, k, cycle):
        rng, led = random.Random(k * 1000 + cycle), self.ledger
        mine = [g for g in sorted(led.present) if g.startswith(f"http://example.org/w{k}/")]
        j = 0
        while not stop.is_set():
            op = rng.random()
            if op < 0.15 and mine:
                g = mine.pop(rng.randrange(len(mine)))
                with led.lock:
                    led.busy.add(g)
                drop = True
                req = lambda: server.update(f"DROP GRAPH <{g}>")
            else:
                g = f"http://example.org/w{k}/c{cycle}/{j}"
                j += 1
                drop = False
                if op < 0.55:
                    req = lambda: server.request("POST", "/data?graph=" + g, graph_body(g, True),
                                                 {"Content-Type": "text/turtle"})
                else:
                    req = lambda: server.update(f"INSERT DATA {{ GRAPH <{g}> {{ {graph_body(g, False)} }} }}")
            try:
                r = req()
            except (OSError, http.client.HTTPException) as e:  # rkgd died mid-request
                with led.lock:
                    led.in_flight.add(g)
                if not self.killing.is_set():
                    self.fail_later(f"write {g} while rkgd was up: {e!r}")
                return
            with led.lock:
                led.busy.discard(g)
                if r.status // 100 != 2:
                    self.fail_later(f"{'DROP' if drop else 'write'} {g}: {r.status} {r.text[:200]}")
                    return
                led.acks += 1
                if drop:
                    led.present.discard(g)
                    led.dropped.add(g)
                else:
                    led.present.add(g)
                    mine.append(g)

    def reader(self, server, stop):
        led = self.ledger
        while not stop.is_set():
            before = led.snapshot()
            try:
                r = server.query(GRAPHS, JSON)
                seen = {b["g"]["value"]: int(b["n"]["value"])
                        for b in json.loads(r.text)["results"]["bindings"]} if r.status == 200 else None
            except (OSError, http.client.HTTPException, ValueError) as e:
                if not self.killing.is_set():
                    self.fail_later(f"read while rkgd was up: {e!r}")
                return  # killed mid-answer
            if seen is None:
                if not self.killing.is_set():
                    self.fail_later(f"read: {r.status} {r.text[:200]}")
                return
            partial = {g: n for g, n in seen.items() if n != TRIPLES}
            if partial:
                self.fail_later(f"a reader saw part of a transaction: {sorted(partial.items())[:5]}")
            with led.lock:
                missing = before - set(seen) - led.busy - led.dropped
            if missing:
                self.fail_later(f"a reader missed acknowledged writes: {sorted(missing)[:5]}")
            self.reads += 1

    def check_store(self, server):
        led = self.ledger
        r = server.query(GRAPHS, JSON)
        self.assertEqual(r.status, 200, r.text)
        seen = {b["g"]["value"]: int(b["n"]["value"]) for b in json.loads(r.text)["results"]["bindings"]}
        # An acknowledged graph whose DROP was in flight may be gone: that drop committed.
        lost = sorted(led.present - led.in_flight - set(seen))
        self.assertEqual(lost, [], f"{len(lost)} of {len(led.present)} acknowledged writes lost")
        back = sorted(led.dropped & set(seen))
        self.assertEqual(back, [], "acknowledged drops undone")
        partial = {g: n for g, n in seen.items() if n != TRIPLES}
        self.assertEqual(partial, {}, "partial transactions in the store")
        unknown = sorted(set(seen) - led.present - led.in_flight)
        self.assertEqual(unknown, [], "graphs no client wrote")
        # Settle the writes that were in flight: whatever the store kept is now the truth.
        for g in led.in_flight:
            if g in seen:
                led.present.add(g)
                led.dropped.discard(g)
            else:
                led.present.discard(g)
        led.in_flight.clear()
        return len(seen)

    def integrity(self, db):
        out = subprocess.run([os.environ["RKG"], "stats", "--db", db, "--check"],
                             capture_output=True, text=True)
        self.assertEqual(out.returncode, 0, out.stdout + out.stderr)
        self.assertIn("integrity ok", " ".join(out.stdout.split()), out.stdout)

    def test_sigkill_during_acknowledged_writes_with_readers(self):
        server = Rkgd()
        started = time.monotonic()
        try:
            for cycle in range(CYCLES):
                stop = threading.Event()
                threads = [self.thread(self.writer, server, stop, k, cycle) for k in range(3)]
                threads += [self.thread(self.reader, server, stop) for _ in range(3)]
                for t in threads:
                    t.start()
                time.sleep(self.rng.uniform(0.2, 0.7))
                self.killing.set()
                server.stop(signal.SIGKILL)
                stop.set()
                for t in threads:
                    t.join()
                self.assertEqual(self.failures, [], server.log_text()[-2000:])
                self.integrity(server.db)
                self.killing.clear()
                server.start()
                graphs = self.check_store(server)
            self.assertGreater(self.ledger.acks, 10 * CYCLES)
            # Queries run at SCHED_IDLE: on a machine busy with other work they get few turns.
            self.assertGreater(self.reads, 0)
            print(f"{CYCLES} SIGKILLs in {time.monotonic() - started:.1f} s: "
                  f"{self.ledger.acks} acknowledged writes (now {graphs} graphs, "
                  f"{len(self.ledger.dropped)} dropped), {self.reads} reads, 0 lost, integrity ok")
        finally:
            server.close()


if __name__ == "__main__":
    unittest.main()
