# SPDX-License-Identifier: MIT
"""The connection layer on raw sockets: pipelined requests answered in order, Expect:
100-continue, Connection: close, malformed requests get a 400 with a message, many requests
on one connection, and a live event stream whose events arrive while it stays open."""
import json
import os
import socket
import time
import unittest
import urllib.parse

from rkgd_harness import RkgdTest

ACCEPT_JSON = "Accept: application/sparql-results+json\r\n"


def get(path, extra=""):
    return f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1\r\n{extra}\r\n".encode()


def sparql_get(query):
    return get("/sparql?" + urllib.parse.urlencode({"query": query}), ACCEPT_JSON)


class Reader:
    """Reads HTTP/1.1 responses with Content-Length (or chunked) off one socket."""

    def __init__(self, sock):
        self.sock = sock
        self.buf = b""

    def _fill(self):
        data = self.sock.recv(65536)
        if not data:
            raise EOFError("connection closed")
        self.buf += data

    def line(self):
        while b"\r\n" not in self.buf:
            self._fill()
        line, self.buf = self.buf.split(b"\r\n", 1)
        return line

    def exactly(self, n):
        while len(self.buf) < n:
            self._fill()
        out, self.buf = self.buf[:n], self.buf[n:]
        return out

    def head(self):
        status = int(self.line().split()[1])
        headers = {}
        while True:
            line = self.line()
            if not line:
                return status, headers
            k, v = line.decode().split(":", 1)
            headers[k.strip().lower()] = v.strip()

    def response(self):
        status, headers = self.head()
        if headers.get("transfer-encoding") == "chunked":
            body = b""
            while True:
                size = int(self.line(), 16)
                chunk = self.exactly(size)
                self.line()
                if size == 0:
                    return status, headers, body
                body += chunk
        return status, headers, self.exactly(int(headers.get("content-length", "0")))


class Connection(RkgdTest):
    def connect(self):
        s = socket.create_connection(("127.0.0.1", self.server.port), timeout=10)
        self.addCleanup(s.close)
        return s, Reader(s)

    def test_pipelined_requests_are_answered_in_order(self):
        s, r = self.connect()
        s.sendall(sparql_get("ASK {}") + get("/health") +
                  sparql_get("SELECT (1 AS ?x) {}"))
        status, _, body = r.response()
        self.assertEqual(status, 200)
        self.assertTrue(json.loads(body)["boolean"])
        status, _, body = r.response()
        self.assertEqual((status, json.loads(body)["status"]), (200, "ok"))
        status, _, body = r.response()
        self.assertEqual(json.loads(body)["results"]["bindings"][0]["x"]["value"], "1")

    def test_many_requests_on_one_connection(self):
        s, r = self.connect()
        for i in range(200):  # the same query over and over: later runs take the cheap path
            s.sendall(sparql_get(f"SELECT ?x {{ VALUES ?x {{ {i % 3} }} }}"))
            status, headers, body = r.response()
            self.assertEqual(status, 200)
            self.assertEqual(json.loads(body)["results"]["bindings"][0]["x"]["value"],
                             str(i % 3))
            self.assertNotEqual(headers.get("connection"), "close")
        metrics = self.server.request("GET", "/metrics").text
        line = [x for x in metrics.splitlines() if x.startswith("rkg_queries_on_http_thread_total")]
        self.assertGreater(int(line[0].split()[1]), 100, line)

    def test_expect_100_continue(self):
        s, r = self.connect()
        body = urllib.parse.urlencode({"query": "ASK {}"}).encode()
        s.sendall(b"POST /sparql HTTP/1.1\r\nHost: 127.0.0.1\r\n" + ACCEPT_JSON.encode() +
                  b"Content-Type: application/x-www-form-urlencoded\r\n"
                  b"Expect: 100-continue\r\nContent-Length: " + str(len(body)).encode() +
                  b"\r\n\r\n")
        # The interim answer must arrive before the body is sent.
        status, _ = r.head()
        self.assertEqual(status, 100)
        s.sendall(body)
        status, _, answer = r.response()
        self.assertEqual(status, 200)
        self.assertTrue(json.loads(answer)["boolean"])

    def test_connection_close_is_honoured(self):
        s, r = self.connect()
        s.sendall(get("/health", "Connection: close\r\n"))
        status, headers, _ = r.response()
        self.assertEqual(status, 200)
        self.assertEqual(headers.get("connection"), "close")
        s.settimeout(5)
        self.assertEqual(s.recv(100), b"", "the server must close the connection")

    def test_malformed_requests_get_400_with_a_message(self):
        for raw in (b"NOT-HTTP\r\n\r\n", b"GET /sparql HTTP/9.9\r\nHost: x\r\n\r\n",
                    b"POST /sparql HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\nzz\r\n",
                    b"GET /sparql?query=ASK%ZZ HTTP/1.1\r\nHost: x\r\n\r\n"):
            s, r = self.connect()
            s.sendall(raw)
            status, _, body = r.response()
            self.assertEqual(status, 400, raw)
            self.assertIn("error", json.loads(body), raw)

    @unittest.skipIf(os.environ.get("RKG_WITH_EXECUTOR") == "0", "no executor in this build (RKG_ONLY)")
    def test_live_events_arrive_while_the_stream_is_open(self):
        task = {"id": "live", "tickRate": 10, "tree": {
            "type": "Repeat", "params": {"numCycles": -1},
            "children": [{"type": "AlwaysSuccess"}]}}
        r0 = self.server.request("POST", "/tasks", json.dumps(task),
                                 {"Content-Type": "application/json"})
        self.assertEqual(r0.status, 201, r0.text)
        try:
            s, r = self.connect()
            s.sendall(get("/tasks/live/events"))
            status, headers = r.head()
            self.assertEqual(status, 200)
            self.assertEqual(headers.get("content-type"), "text/event-stream")
            # The first event, while the task still runs (the stream has not ended).
            size = int(r.line(), 16)
            self.assertIn(b"event: state", r.exactly(size))
        finally:
            self.server.request("POST", "/tasks/live/cancel")
        deadline = time.time() + 20
        while time.time() < deadline:
            state = json.loads(self.server.request("GET", "/tasks/live").text)["state"]
            if state != "Executing":
                break
            time.sleep(0.1)


if __name__ == "__main__":
    unittest.main()
