# SPDX-License-Identifier: MIT
"""Issue 20 failure 4: idle and slow connections must not block anyone. 1,000 idle sockets, 70
connections with partial headers and keep-alive connections left open: a new client's
`ASK {}` and `/health` are answered at once; bad Content-Length values are answered without
waiting; idle and slow connections are closed by their timeouts; the per-address cap closes
the oldest idle connection to make room. (Limits here are generous against a loaded machine:
tests/bench/server/idle_socket_probe.py measures the real figures.)"""
import json
import socket
import time
import unittest
import urllib.parse

from rkgd_harness import Rkgd, RkgdTest, raise_fd_limit, read_response, rss_kib

ASK = "GET /sparql?" + urllib.parse.urlencode({"query": "ASK {}"}) + " HTTP/1.1\r\n" \
      "Host: 127.0.0.1\r\nAccept: application/sparql-results+json\r\n\r\n"


class IdleConnections(RkgdTest):
    # No per-address cap: every socket here comes from 127.0.0.1, and this test is about
    # 1,000 idle sockets holding no worker (the cap has its own test below).
    flags = ("--max-connections-per-client", "0")

    def setUp(self):
        if raise_fd_limit(4096) < 2200:
            self.skipTest("needs 2,200 file descriptors")
        super().setUp()
        self.socks = []

    def tearDown(self):
        for s in self.socks:
            s.close()
        super().tearDown()

    def open(self, n, first=b""):
        for _ in range(n):
            s = socket.create_connection(("127.0.0.1", self.server.port), timeout=10)
            if first:
                s.sendall(first)
            self.socks.append(s)

    def timed(self, raw):
        start = time.monotonic()
        with socket.create_connection(("127.0.0.1", self.server.port), timeout=10) as s:
            s.sendall(raw)
            status, body = read_response(s)
        return status, body, time.monotonic() - start

    def test_a_thousand_idle_sockets_block_nobody(self):
        self.open(1000)
        rss_before = rss_kib(self.server.proc.pid)
        time.sleep(0.3)  # let the server accept them all
        status, body, took = self.timed(ASK.encode())
        self.assertEqual(status, 200, body)
        self.assertTrue(json.loads(body)["boolean"])
        self.assertLess(took, 1.0, f"ASK took {took:.3f} s under 1,000 idle sockets")
        status, body, took = self.timed(b"GET /health HTTP/1.1\r\nHost: x\r\n\r\n")
        self.assertEqual(status, 200, body)
        self.assertLess(took, 1.0, f"/health took {took:.3f} s under 1,000 idle sockets")
        metrics = self.server.request("GET", "/metrics").text
        open_now = [l for l in metrics.splitlines() if l.startswith("rkg_http_connections ")]
        self.assertGreaterEqual(int(float(open_now[0].split()[1])), 1000, open_now)
        workers = [l for l in metrics.splitlines() if l.startswith("rkg_http_workers ")]
        self.assertLessEqual(int(float(workers[0].split()[1])), 8, "idle sockets hold no worker")
        self.assertLess(rss_kib(self.server.proc.pid) - rss_before, 64 * 1024)

    def test_partial_headers_and_keep_alive_block_nobody(self):
        self.open(70, b"GET /sparql?query=ASK HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ")
        for _ in range(50):  # keep-alive connections after one request each, left open
            s = socket.create_connection(("127.0.0.1", self.server.port), timeout=10)
            s.sendall(b"GET /health HTTP/1.1\r\nHost: x\r\n\r\n")
            self.assertEqual(read_response(s)[0], 200)
            self.socks.append(s)
        time.sleep(0.3)
        status, body, took = self.timed(ASK.encode())
        self.assertEqual(status, 200, body)
        self.assertLess(took, 1.0, f"ASK took {took:.3f} s beside 70 partial heads")

    def test_bad_content_length_is_answered_at_once(self):
        for value, status in ((b"-1", 400), (b"abc", 400), (b"1e3", 400),
                              (b"99999999999999999999", 400), (b"1, 2", 400),
                              (b"999999999999", 413)):
            raw = (b"POST /sparql HTTP/1.1\r\nHost: x\r\nContent-Type: application/sparql-query"
                   b"\r\nContent-Length: " + value + b"\r\n\r\n")
            got, body, took = self.timed(raw)
            self.assertEqual(got, status, (value, body))
            self.assertIn(b"error", body)
            self.assertLess(took, 1.0, f"Content-Length {value!r} took {took:.3f} s")

    def test_a_post_without_a_length_has_no_body(self):
        got, body, took = self.timed(b"POST /sparql HTTP/1.1\r\nHost: x\r\n"
                                     b"Content-Type: application/sparql-query\r\n\r\n")
        self.assertEqual(got, 400, body)  # an empty query, at once (not after a read timeout)
        self.assertLess(took, 1.0)


class Timeouts(RkgdTest):
    flags = ("--keep-alive-timeout-ms", "300", "--header-timeout-ms", "300",
             "--body-timeout-ms", "500")

    def test_idle_and_slow_connections_are_closed(self):
        idle = socket.create_connection(("127.0.0.1", self.server.port), timeout=5)
        slow = socket.create_connection(("127.0.0.1", self.server.port), timeout=5)
        slow.sendall(b"GET /health HTTP/1.1\r\nHost:")
        try:
            start = time.monotonic()
            self.assertEqual(idle.recv(100), b"", "an idle connection is closed")
            self.assertLess(time.monotonic() - start, 3)
            status, body = read_response(slow)
            self.assertEqual(status, 408, body)
        finally:
            idle.close()
            slow.close()

    def test_a_body_that_does_not_arrive_gets_408(self):
        with socket.create_connection(("127.0.0.1", self.server.port), timeout=5) as s:
            s.sendall(b"POST /sparql HTTP/1.1\r\nHost: x\r\nContent-Type: application/sparql-query"
                      b"\r\nContent-Length: 100\r\n\r\nASK")
            start = time.monotonic()
            status, body = read_response(s)
            self.assertEqual(status, 408, body)
            self.assertLess(time.monotonic() - start, 3)


class PerClientCap(RkgdTest):
    flags = ("--max-connections-per-client", "20")

    def test_the_oldest_idle_connection_makes_room(self):
        socks = [socket.create_connection(("127.0.0.1", self.server.port), timeout=5)
                 for _ in range(20)]
        try:
            time.sleep(0.3)
            with socket.create_connection(("127.0.0.1", self.server.port), timeout=5) as s:
                s.sendall(ASK.encode())
                self.assertEqual(read_response(s)[0], 200)
            self.assertEqual(socks[0].recv(100), b"", "the oldest idle one was closed")
            m = self.server.request("GET", "/metrics").text
            self.assertRegex(m, r"rkg_http_evicted_total [1-9]")
        finally:
            for s in socks:
                s.close()


if __name__ == "__main__":
    unittest.main()
