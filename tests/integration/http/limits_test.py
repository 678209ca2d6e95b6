# SPDX-License-Identifier: MIT
"""Configured limits: body size (413), query deadline (504), result rows, concurrent queries
(503 + Retry-After)."""
import threading
import time
import unittest

from rkgd_harness import RkgdTest

# A four-way cross product over 300 subjects with a filter on every solution: 8.1 billion
# solutions, far beyond any deadline however fast the machine (three ways finished in time).
SLOW = ("SELECT (COUNT(*) AS ?n) WHERE { ?a <http://p> ?x . ?b <http://p> ?y . ?c <http://p> ?z ."
        " ?d <http://p> ?w FILTER(?x + ?y + ?z + ?w > -1) }")


def fill(server, n=300):
    data = "".join(f"<http://s/{i}> <http://p> {i} .\n" for i in range(n))
    r = server.request("PUT", "/data?default", data, {"Content-Type": "text/turtle"})
    assert r.status == 204, r.text


class Limits(RkgdTest):
    flags = ("--max-body-bytes", "20000", "--query-timeout-ms", "1500", "--max-result-rows", "3",
             "--max-concurrent-queries", "1", "--retry-after", "2")

    def test_body_too_large(self):
        r = self.server.request("POST", "/sparql", "x" * 30000, {"Content-Type": "application/sparql-update"})
        self.assertError(r, 413)

    def test_deadline(self):
        fill(self.server)
        start = time.time()
        r = self.server.query(SLOW, "application/sparql-results+json")
        self.assertError(r, 504)
        self.assertLess(time.time() - start, 10)

    def test_result_rows(self):
        fill(self.server, 10)
        r = self.server.query("SELECT ?s { ?s ?p ?o }", "text/csv")
        self.assertEqual(len(r.text.strip().splitlines()), 1 + 3, r.text)

    def test_too_many_queries(self):
        fill(self.server)
        slow = {}
        t = threading.Thread(target=lambda: slow.update(r=self.server.query(SLOW, "text/csv")))
        t.start()
        time.sleep(0.4)  # the slow query holds the only slot until its deadline
        r = self.server.query("ASK {}", "text/csv")
        t.join()
        self.assertError(r, 503)
        self.assertEqual(r.header("Retry-After"), "2")
        self.assertEqual(slow["r"].status, 504)
        self.assertStatus(self.server.query("ASK {}", "text/csv"), 200)
        m = self.server.request("GET", "/metrics").text
        self.assertIn("rkg_queries_rejected_total 1", m)


if __name__ == "__main__":
    unittest.main()
