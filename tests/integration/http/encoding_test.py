# SPDX-License-Identifier: MIT
"""Response compression. Debian's cpp-httplib is built with Brotli and compressed every text
and JSON reply at Brotli's quality 11 when a client's Accept-Encoding named br (a 64 KiB CSV
answer took 344 ms instead of 23 ms); rkgd's front end now shows httplib only gzip or nothing
(server/detail/connection_hub: rewriteAcceptEncoding). Each case asserts the coding used and
that the body is the identity answer; the latency bound is generous against a loaded machine."""
import gzip
import statistics
import time
import unittest
import urllib.parse

from rkgd_harness import RkgdTest

SELECT = "SELECT ?s ?p ?o WHERE { ?s ?p ?o } ORDER BY ?s"


class Encoding(RkgdTest):
    def setUp(self):
        super().setUp()
        lines = [f"<http://example.org/item/{i}> <http://example.org/label> "
                 f"\"item number {i} of the encoding test, padded to make the CSV large\" ."
                 for i in range(600)]
        r = self.server.request("PUT", "/data?default", "\n".join(lines),
                                {"Content-Type": "application/n-triples"})
        self.assertIn(r.status, (200, 201, 204), r.text)

    def csv(self, accept_encoding=None):
        headers = {"Accept": "text/csv"}
        if accept_encoding is not None:
            headers["Accept-Encoding"] = accept_encoding
        start = time.perf_counter()
        r = self.server.request("GET", "/sparql?" + urllib.parse.urlencode({"query": SELECT}),
                                headers=headers)
        elapsed = time.perf_counter() - start
        self.assertStatus(r, 200)
        return r, elapsed

    def test_br_is_never_used_and_gzip_is_preferred(self):
        plain, _ = self.csv()
        self.assertIsNone(plain.header("Content-Encoding"))
        self.assertGreater(len(plain.body), 64 * 1024)  # the 64 KiB answer
        cases = {
            "br, gzip": "gzip",
            "gzip, deflate, br": "gzip",
            "br": None,
            "br;q=1, gzip;q=0": None,
            "gzip;q=0": None,
            "*": "gzip",
            "identity": None,
        }
        for header, expected in cases.items():
            r, _ = self.csv(header)
            self.assertEqual(r.header("Content-Encoding"), expected, header)
            body = gzip.decompress(r.body) if expected == "gzip" else r.body
            self.assertEqual(body, plain.body, header)

    def test_br_clients_are_answered_as_fast_as_others(self):
        plain = statistics.median(self.csv()[1] for _ in range(5))
        br = statistics.median(self.csv("br, gzip")[1] for _ in range(5))
        br_only = statistics.median(self.csv("br")[1] for _ in range(5))
        # Brotli at quality 11 took 15x the plain time here; gzip (level 6) costs a few ms.
        bound = 3 * plain + 0.1
        self.assertLess(br, bound, f"br, gzip: {br * 1e3:.1f} ms, plain {plain * 1e3:.1f} ms")
        self.assertLess(br_only, bound, f"br: {br_only * 1e3:.1f} ms, plain {plain * 1e3:.1f} ms")


if __name__ == "__main__":
    unittest.main()
