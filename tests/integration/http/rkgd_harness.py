# SPDX-License-Identifier: MIT
"""Starts rkgd on a free loopback port for a test and sends it HTTP requests."""
import os
import resource
import shutil
import signal
import socket
import subprocess
import tempfile
import time
import unittest
import urllib.error
import urllib.parse
import urllib.request


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def raise_fd_limit(n):
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    if soft < n:
        resource.setrlimit(resource.RLIMIT_NOFILE, (min(n, hard), hard))
    return resource.getrlimit(resource.RLIMIT_NOFILE)[0]


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def read_response(sock, timeout=10):
    """Status and body of one Content-Length response (or of what came before close)."""
    sock.settimeout(timeout)
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = sock.recv(65536)
        if not chunk:
            break
        data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    lines = head.decode("latin-1").split("\r\n")
    status = int(lines[0].split()[1]) if lines and lines[0] else 0
    length, chunked = 0, False
    for line in lines[1:]:
        k, _, v = line.partition(":")
        if k.strip().lower() == "content-length":
            length = int(v)
        if k.strip().lower() == "transfer-encoding" and "chunked" in v.lower():
            chunked = True
    if chunked:  # a slow small answer may stream (rkgd waits 50 ms for it to finish)
        while not body.endswith(b"0\r\n\r\n"):
            chunk = sock.recv(65536)
            if not chunk:
                break
            body += chunk
        out = b""
        while body:
            size_line, _, rest = body.partition(b"\r\n")
            size = int(size_line, 16)
            if size == 0:
                break
            out, body = out + rest[:size], rest[size + 2:]
        return status, out
    while len(body) < length:
        chunk = sock.recv(65536)
        if not chunk:
            break
        body += chunk
    return status, body


class Response:
    def __init__(self, status, headers, body):
        self.status = status
        self.headers = headers
        self.body = body

    @property
    def text(self):
        return self.body.decode("utf-8", "replace")

    def header(self, name):
        return self.headers.get(name)


class Rkgd:
    """One rkgd process on its own store under a temporary folder."""

    def __init__(self, *flags, db=None, workdir=None):
        self.owned_dir = workdir is None
        self.dir = workdir or tempfile.mkdtemp(prefix="rkgd_http_")
        self.db = db or os.path.join(self.dir, "store.db")
        self.flags = list(flags)
        self.proc = None
        self.port = None
        self.start()

    def start(self):
        self.port = free_port()
        self.log = open(os.path.join(self.dir, "rkgd.log"), "ab")
        self.proc = subprocess.Popen(
            [os.environ["RKGD"], "--db", self.db, "--port", str(self.port)] + self.flags,
            stdout=self.log, stderr=self.log)
        deadline = time.time() + 20
        while time.time() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError("rkgd exited: " + self.log_text())
            try:
                if self.request("GET", "/health", timeout=1).status == 200:
                    return
            except OSError:
                pass
            time.sleep(0.05)
        raise RuntimeError("rkgd did not answer /health")

    def log_text(self):
        with open(os.path.join(self.dir, "rkgd.log"), "rb") as f:
            return f.read().decode("utf-8", "replace")

    def url(self, path):
        return f"http://127.0.0.1:{self.port}{path}"

    def request(self, method, path, body=None, headers=None, timeout=60):
        if isinstance(body, str):
            body = body.encode()
        req = urllib.request.Request(self.url(path), data=body, method=method, headers=headers or {})
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                return Response(r.status, r.headers, r.read())
        except urllib.error.HTTPError as e:
            return Response(e.code, e.headers, e.read())

    def query(self, sparql, accept=None, method="GET", **params):
        params = {"query": sparql, **params}
        headers = {"Accept": accept} if accept else {}
        if method == "GET":
            return self.request("GET", "/sparql?" + urllib.parse.urlencode(params), headers=headers)
        headers["Content-Type"] = "application/x-www-form-urlencoded"
        return self.request("POST", "/sparql", urllib.parse.urlencode(params), headers)

    def update(self, sparql, headers=None):
        h = {"Content-Type": "application/sparql-update", **(headers or {})}
        return self.request("POST", "/sparql", sparql, h)

    def stop(self, sig=signal.SIGTERM, timeout=30):
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(sig)
            try:
                self.proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        rc = self.proc.returncode if self.proc else None
        self.proc = None
        self.log.close()
        return rc

    def close(self):
        self.stop()
        if self.owned_dir:
            shutil.rmtree(self.dir, ignore_errors=True)


class RkgdTest(unittest.TestCase):
    """A test case with `self.server`, started with `flags` and stopped afterwards."""

    flags = ()

    def setUp(self):
        self.server = Rkgd(*self.flags)

    def tearDown(self):
        alive = self.server.proc is not None and self.server.proc.poll() is None
        log = self.server.log_text()
        self.server.close()
        self.assertTrue(alive, "rkgd died during the test:\n" + log)

    def assertStatus(self, response, status):
        self.assertEqual(response.status, status, response.text)

    def assertError(self, response, status):
        """A 4xx/5xx with a message in the body."""
        self.assertEqual(response.status, status, response.text)
        self.assertTrue(response.text.strip(), "an error needs a message")
