# SPDX-License-Identifier: MIT
"""Bearer tokens on every write route, read-only mode, CORS only when configured, LOAD
confined to its folder, loopback by default."""
import os
import unittest
import urllib.parse

from rkgd_harness import Rkgd, RkgdTest

G = "/data?graph=" + urllib.parse.quote("http://example.org/g", safe="")
NT = {"Content-Type": "application/n-triples"}


class Tokens(unittest.TestCase):
    def test_writes_need_a_listed_token(self):
        import tempfile
        d = tempfile.mkdtemp(prefix="rkgd_tok_")
        tokens = os.path.join(d, "tokens")
        with open(tokens, "w") as f:
            f.write("# writers\nalpha\nbeta\n")
        os.chmod(tokens, 0o600)
        s = Rkgd("--token-file", tokens, workdir=d)
        try:
            r = s.update("INSERT DATA { <http://a> <http://b> 1 }")
            self.assertEqual(r.status, 401, r.text)
            self.assertIn("Bearer", r.header("WWW-Authenticate"))
            self.assertEqual(s.update("INSERT DATA { <http://a> <http://b> 1 }",
                                      {"Authorization": "Bearer gamma"}).status, 403)
            self.assertEqual(s.update("INSERT DATA { <http://a> <http://b> 1 }",
                                      {"Authorization": "Bearer beta"}).status, 200)
            self.assertEqual(s.request("PUT", G, "<http://a> <http://b> <http://c> .", NT).status, 401)
            self.assertEqual(s.request("DELETE", "/data?default").status, 401)
            self.assertEqual(s.request("POST", G, "<http://a> <http://b> <http://c> .",
                                       {**NT, "Authorization": "Bearer alpha"}).status, 201)
            # Reads stay open.
            self.assertEqual(s.query("ASK { <http://a> <http://b> 1 }", "text/csv").text, "_askResult\r\ntrue\r\n")
            self.assertEqual(s.request("GET", G).status, 200)
        finally:
            s.close()
            import shutil
            shutil.rmtree(d, ignore_errors=True)


class ReadOnly(unittest.TestCase):
    def test_read_only_refuses_writes(self):
        s = Rkgd()
        s.update("INSERT DATA { <http://a> <http://b> 1 }")
        s.stop()
        s.flags = ["--read-only"]
        s.start()
        try:
            self.assertEqual(s.update("CLEAR ALL").status, 403)
            self.assertEqual(s.request("PUT", "/data?default", "", NT).status, 403)
            self.assertEqual(s.query("ASK { <http://a> <http://b> 1 }", "text/csv").text, "_askResult\r\ntrue\r\n")
        finally:
            s.close()


class NoCorsByDefault(RkgdTest):
    def test_no_cors_headers(self):
        r = self.server.request("GET", "/sparql?query=ASK%7B%7D", headers={"Origin": "http://evil.example"})
        self.assertIsNone(r.header("Access-Control-Allow-Origin"))

    def test_loopback_by_default(self):
        self.assertIn("http://127.0.0.1:", self.server.log_text())


class Cors(RkgdTest):
    flags = ("--cors-origin", "https://ui.example")

    def test_cors_when_configured(self):
        r = self.server.request("GET", "/sparql?query=ASK%7B%7D", headers={"Origin": "https://ui.example"})
        self.assertEqual(r.header("Access-Control-Allow-Origin"), "https://ui.example")
        p = self.server.request("OPTIONS", "/sparql", headers={"Origin": "https://ui.example",
                                                               "Access-Control-Request-Method": "POST"})
        self.assertEqual(p.status, 204)
        self.assertIn("POST", p.header("Access-Control-Allow-Methods"))


class Load(unittest.TestCase):
    def test_load_confined_to_the_load_folder(self):
        import shutil
        import tempfile
        d = tempfile.mkdtemp(prefix="rkgd_load_")
        inside = os.path.join(d, "import")
        os.mkdir(inside)
        with open(os.path.join(inside, "ok.ttl"), "w") as f:
            f.write("<http://l> <http://p> 1 .\n")
        with open(os.path.join(d, "secret.ttl"), "w") as f:
            f.write("<http://secret> <http://p> 1 .\n")
        os.symlink(os.path.join(d, "secret.ttl"), os.path.join(inside, "link.ttl"))
        s = Rkgd("--load-dir", inside, workdir=d)
        try:
            self.assertEqual(s.update(f"LOAD <file://{inside}/ok.ttl> INTO GRAPH <http://g>").status, 200)
            self.assertEqual(s.query("ASK { GRAPH <http://g> { <http://l> ?p ?o } }", "text/csv").text,
                             "_askResult\r\ntrue\r\n")
            for iri in [f"file://{d}/secret.ttl", f"file://{inside}/../secret.ttl",
                        f"file://{inside}/%2E%2E/secret.ttl", f"file://{inside}/link.ttl",
                        "http://127.0.0.1:1/x.ttl", "file:///etc/passwd"]:
                r = s.update(f"LOAD <{iri}>")
                self.assertEqual(r.status, 403, iri + " " + r.text)
            self.assertEqual(s.query("ASK { <http://secret> ?p ?o }", "text/csv").text, "_askResult\r\nfalse\r\n")
            self.assertEqual(s.update(f"LOAD <file://{inside}/missing.ttl>").status // 100, 4)
            self.assertEqual(s.update(f"LOAD SILENT <file://{inside}/missing.ttl>").status, 200)
        finally:
            s.close()
            shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
