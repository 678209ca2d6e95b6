# SPDX-License-Identifier: MIT
"""Readers never wait for the writer; concurrent writers share commits and none is lost."""
import json
import threading
import time
import unittest

from rkgd_harness import RkgdTest

COUNT = "SELECT (COUNT(*) AS ?n) WHERE { ?s ?p ?o }"


def count(server):
    r = server.query(COUNT, "application/sparql-results+json")
    assert r.status == 200, r.text
    return int(json.loads(r.text)["results"]["bindings"][0]["n"]["value"])


class Concurrency(RkgdTest):
    def union_count(self):
        r = self.server.query(COUNT, "application/sparql-results+json", **{"union-default-graph": "true"})
        self.assertEqual(r.status, 200, r.text)
        return int(json.loads(r.text)["results"]["bindings"][0]["n"]["value"])

    def test_readers_answer_during_a_long_write(self):
        self.server.update("INSERT DATA { <http://seed> <http://p> 1 }")
        # rkgd may seed named graphs (a knowledge base) into a fresh store: count them too.
        before = self.union_count()
        big = "".join(f"<http://s/{i}> <http://p> \"v{i}\" .\n" for i in range(400000))
        done = {}

        def write():
            t0 = time.time()
            done["r"] = self.server.request("PUT", "/data?graph=http://big", big,
                                            {"Content-Type": "application/n-triples"}, timeout=240)
            done["secs"] = time.time() - t0

        w = threading.Thread(target=write)
        w.start()
        latencies, seen = [], []
        while w.is_alive():
            t0 = time.time()
            seen.append(count(self.server))
            latencies.append(time.time() - t0)
            time.sleep(0.01)
        w.join()
        self.assertEqual(done["r"].status, 201, done["r"].text)
        self.assertGreater(len(latencies), 3, f"write took {done['secs']:.2f}s")
        # Readers saw the snapshot before the write (1 quad) and never a partial write.
        self.assertTrue(all(n == 1 or n == 400001 for n in seen), seen)
        self.assertLess(max(latencies), 1.0, f"reader latencies {sorted(latencies)[-5:]} during a {done['secs']:.1f}s write")
        self.assertEqual(count(self.server), 1)  # the default graph only
        self.assertEqual(self.union_count(), before + 400000)

    def test_concurrent_writers_all_land_with_group_commit(self):
        errors = []

        def client(k):
            for j in range(25):
                triples = " ".join(f"<http://c{k}/{j}> <http://p> {t} ." for t in range(12))
                try:
                    r = self.server.update(f"INSERT DATA {{ {triples} }}")
                except OSError as e:  # a refused or reset connection is a failure too
                    errors.append(repr(e))
                    continue
                if r.status != 200:
                    errors.append(r.text)

        threads = [threading.Thread(target=client, args=(k,)) for k in range(16)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(errors, [])
        self.assertEqual(count(self.server), 16 * 25 * 12)
        m = self.server.request("GET", "/metrics").text
        writes = int(next(l for l in m.splitlines() if l.startswith("rkg_writes_total ")).split()[1])
        commits = int(next(l for l in m.splitlines() if l.startswith("rkg_commits_total ")).split()[1])
        self.assertEqual(writes, 400)
        self.assertLessEqual(commits, writes)
        # The hot-range cache's gauges (storage/README.md) are exported and agree: memory is
        # held exactly when arrays are, and nothing was refused under the default cap.
        text = self.server.request("GET", "/metrics").text

        def metric(name):
            return float(next(l for l in text.splitlines() if l.startswith(name + " ")).split()[1])

        self.assertEqual(metric("rkg_hot_cache_arrays") == 0, metric("rkg_hot_cache_bytes") == 0)
        self.assertEqual(metric("rkg_hot_cache_refused_total"), 0)
        self.assertGreaterEqual(metric("rkg_hot_cache_builds_total"), metric("rkg_hot_cache_arrays"))


if __name__ == "__main__":
    unittest.main()
