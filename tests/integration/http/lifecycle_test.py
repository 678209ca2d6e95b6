# SPDX-License-Identifier: MIT
"""SIGTERM finishes the writes in flight and stops cleanly; data persists across restarts;
SIGKILL at random moments during write load loses no acknowledged transaction and leaves a
store that passes the integrity check."""
import http.client
import json
import os
import random
import signal
import subprocess
import threading
import time
import unittest

from rkgd_harness import Rkgd

COUNT = "SELECT (COUNT(*) AS ?n) WHERE { GRAPH ?g { ?s ?p ?o } }"


def writer_load(server, acked, stop, k):
    """Sends 12-triple updates, each in its own graph, recording the acknowledged ones."""
    j = 0
    while not stop.is_set():
        g = f"http://w{k}/{j}"
        triples = " ".join(f"<http://s/{t}> <http://p> {t} ." for t in range(12))
        try:
            r = server.update(f"INSERT DATA {{ GRAPH <{g}> {{ {triples} }} }}")
        except (OSError, http.client.HTTPException):  # killed mid-request: not acknowledged
            return
        if r.status == 200:
            acked.append(g)
        j += 1


def present_graphs(server):
    r = server.query("SELECT ?g (COUNT(*) AS ?n) WHERE { GRAPH ?g { ?s ?p ?o } } GROUP BY ?g",
                     "application/sparql-results+json")
    assert r.status == 200, r.text
    return {b["g"]["value"]: int(b["n"]["value"]) for b in json.loads(r.text)["results"]["bindings"]}


def integrity_ok(db):
    out = subprocess.run([os.environ["RKG"], "stats", "--db", db, "--check"], capture_output=True, text=True)
    return out.returncode == 0, out.stdout + out.stderr


class Lifecycle(unittest.TestCase):
    def test_sigterm_commits_writes_in_flight_and_restart_keeps_them(self):
        s = Rkgd()
        try:
            acked, stop = [], threading.Event()
            threads = [threading.Thread(target=writer_load, args=(s, acked, stop, k)) for k in range(8)]
            for t in threads:
                t.start()
            time.sleep(1.0)
            rc = s.stop(signal.SIGTERM)
            stop.set()
            for t in threads:
                t.join()
            self.assertEqual(rc, 0, s.log_text())
            self.assertIn("stopped", s.log_text())
            self.assertGreater(len(acked), 10)
            s.start()
            graphs = present_graphs(s)
            missing = [g for g in acked if graphs.get(g) != 12]
            self.assertEqual(missing, [])
            ok, text = integrity_ok(s.db)
            self.assertTrue(ok, text)
        finally:
            s.close()

    def test_sigkill_during_write_load_loses_no_acknowledged_write(self):
        s = Rkgd()
        rng = random.Random(4)
        all_acked = []
        try:
            for _ in range(20):
                acked, stop = [], threading.Event()
                threads = [threading.Thread(target=writer_load, args=(s, acked, stop, k + 100 * len(all_acked)))
                           for k in range(4)]
                for t in threads:
                    t.start()
                time.sleep(rng.uniform(0.05, 0.4))
                s.stop(signal.SIGKILL)
                stop.set()
                for t in threads:
                    t.join()
                all_acked += acked
                ok, text = integrity_ok(s.db)
                self.assertTrue(ok, text)
                s.start()
                graphs = present_graphs(s)
                missing = [g for g in all_acked if graphs.get(g) != 12]
                self.assertEqual(missing, [], f"{len(missing)} of {len(all_acked)} acknowledged writes lost")
            self.assertGreater(len(all_acked), 20)
            print(f"20 SIGKILLs, {len(all_acked)} acknowledged transactions, all present")
        finally:
            s.close()


if __name__ == "__main__":
    unittest.main()
