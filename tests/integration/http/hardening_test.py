# SPDX-License-Identifier: MIT
"""Issue 20 "The failures" 1-6 through HTTP, each against a real rkgd: the input gets a 4xx
(or the status the issue names), the server is alive afterwards (/health) and its memory stays
bounded (VmRSS). Failure 4 (idle connections) is idle_connections_test.py."""
import json
import socket
import time
import unittest
import urllib.parse

from rkgd_harness import RkgdTest, rss_kib

MAX_RSS_KIB = 512 * 1024


def nested(depth, leaf):
    """JSON text of `depth` Inverters around `leaf` (too deep for Python's json encoder)."""
    return '{"type": "Inverter", "children": [' * depth + json.dumps(leaf) + "]}" * depth


class Hardening(RkgdTest):
    flags = ("--no-robot", "--no-kb", "--query-timeout-ms", "3000")

    def assertSurvives(self, response, statuses):
        """The answer has one of `statuses` and a message; the server still answers."""
        self.assertIn(response.status, statuses, response.text[:500])
        self.assertTrue(response.text.strip(), "an error needs a message")
        self.assertEqual(self.server.request("GET", "/health", timeout=10).status, 200)
        self.assertLess(rss_kib(self.server.proc.pid), MAX_RSS_KIB)

    def submit(self, body):
        return self.server.request("POST", "/tasks", json.dumps(body),
                                   {"Content-Type": "application/json"})

    # 1. A task of 10,000 nested Inverters: refused before it is stored, so a restart is fine.
    def test_deeply_nested_task_is_refused_and_not_stored(self):
        r = self.server.request("POST", "/tasks", '{"id": "deep", "tree": ' +
                                nested(10000, {"type": "AlwaysSuccess"}) + "}",
                                {"Content-Type": "application/json"})
        self.assertSurvives(r, (400, 413))
        self.assertIn("depth", r.text.lower())
        self.server.stop()
        self.server.start()
        self.assertEqual(self.server.request("GET", "/tasks/deep").status, 404)

    # 2. Short queries with long flat chains: an answer or a 4xx, never a crash.
    def test_long_expression_and_union_chains(self):
        for q in ("ASK { FILTER(" + "+".join(["1"] * 10000) + " > 0) }",
                  "ASK { FILTER(" + " && ".join(["true"] * 10000) + ") }",
                  "SELECT * { " + " UNION ".join(["{}"] * 10000) + " }"):
            r = self.server.query(q, "application/sparql-results+json", method="POST")
            self.assertSurvives(r, (200, 400, 413))

    # 3. Turtle nested 30,000 deep through the Graph Store Protocol.
    def test_deeply_nested_turtle(self):
        for doc in ("<http://s> <http://p> " + "[ <http://p> " * 30000 + "1" + " ]" * 30000 + " .",
                    "<http://s> <http://p> " + "( " * 30000 + "1" + " )" * 30000 + " ."):
            r = self.server.request("PUT", "/data?default", doc, {"Content-Type": "text/turtle"})
            self.assertSurvives(r, (400, 413))

    # 5. The deadline bounds the whole request.
    def test_long_sequence_path_is_bounded_by_the_deadline(self):
        for steps in (10000, 30000):
            q = "SELECT * { ?s " + "/".join(["<http://p>"] * steps) + " ?o }"
            start = time.monotonic()
            r = self.server.query(q, "application/sparql-results+json", method="POST")
            self.assertSurvives(r, (200, 400, 413, 504))
            self.assertLess(time.monotonic() - start, 3 + 5, f"{steps} steps")

    def test_a_streamed_answer_cut_by_the_deadline_ends_detectably(self):
        data = "".join(f"<http://s/{i}> <http://p> {i} .\n" for i in range(400))
        self.assertEqual(self.server.request("PUT", "/data?default", data,
                                             {"Content-Type": "text/turtle"}).status, 204)
        q = "SELECT * { ?a <http://p> ?x . ?b <http://p> ?y . ?c <http://p> ?z }"
        raw = ("GET /sparql?" + urllib.parse.urlencode({"query": q}) + " HTTP/1.1\r\n"
               "Host: x\r\nAccept: text/tab-separated-values\r\n\r\n").encode()
        start = time.monotonic()
        with socket.create_connection(("127.0.0.1", self.server.port), timeout=20) as s:
            s.sendall(raw)
            data = b""
            while True:
                chunk = s.recv(1 << 20)
                if not chunk:
                    break
                data += chunk
        took = time.monotonic() - start
        head, _, body = data.partition(b"\r\n\r\n")
        self.assertIn(b"200", head.split(b"\r\n")[0])
        self.assertIn(b"chunked", head.lower())
        self.assertFalse(body.endswith(b"\r\n0\r\n\r\n"), "a cut answer has no final chunk")
        self.assertLess(took, 3 + 6, "the deadline (3 s) ends the stream")
        self.assertIn("response cut", self.server.log_text())
        self.assertEqual(self.server.request("GET", "/health").status, 200)

    # 6. Wrong answers to bad input.
    def test_bad_task_parameters_get_400(self):
        leaf = {"type": "Sleep", "name": "s", "params": {"sleepMs": 1e400}}
        r = self.server.request("POST", "/tasks",
                                '{"id": "a", "tree": {"type": "Sleep", "name": "s",'
                                ' "params": {"sleepMs": 1e400}}}',
                                {"Content-Type": "application/json"})
        self.assertSurvives(r, (400,))
        leaf["params"]["sleepMs"] = "10"
        self.assertSurvives(self.submit({"id": "b", "tree": leaf}), (400,))
        self.assertSurvives(self.submit({"id": "c", "scene": "../../../../etc/passwd",
                                         "tree": {"type": "AlwaysSuccess", "name": "x"}}),
                            (400,))

    def test_form_update_obeys_max_body_bytes(self):
        triples = " ".join(f"<http://s/{i}> <http://p> {i} ." for i in range(600))
        body = urllib.parse.urlencode({"update": "INSERT DATA { " + triples + " }"})
        self.assertGreater(len(body), 8192)
        r = self.server.request("POST", "/sparql", body,
                                {"Content-Type": "application/x-www-form-urlencoded"})
        self.assertSurvives(r, (200,))
        self.assertEqual(json.loads(r.text)["inserted"], 600)

    def test_drop_of_a_missing_graph_is_an_execution_error(self):
        r = self.server.update("DROP GRAPH <http://example.org/none>")
        self.assertSurvives(r, (500,))
        self.assertSurvives(self.server.update("DROP SILENT GRAPH <http://example.org/none>"),
                            (200,))


class ConfiguredLimits(RkgdTest):
    """max-query-depth, max-tree-depth and max-tree-nodes are rkgd flags: smaller values refuse
    what the defaults accept, with a 400 naming the limit and its value."""
    flags = ("--no-robot", "--no-kb", "--max-query-depth", "40", "--max-tree-depth", "5",
             "--max-tree-nodes", "12")

    def submit(self, tid, tree):
        return self.server.request("POST", "/tasks", json.dumps({"id": tid, "tree": tree}),
                                   {"Content-Type": "application/json"})

    def test_query_depth(self):
        ok = "ASK { FILTER(" + "+".join(["1"] * 20) + " > 0) }"
        self.assertStatus(self.server.query(ok, "application/sparql-results+json"), 200)
        deep = "ASK { FILTER(" + "+".join(["1"] * 60) + " > 0) }"
        r = self.server.query(deep, "application/sparql-results+json")
        self.assertError(r, 400)
        self.assertIn("max-query-depth = 40", r.text)
        update = "INSERT { <http://s> <http://p> ?x } WHERE { BIND(" + "+".join(["1"] * 60) + " AS ?x) }"
        r = self.server.update(update)
        self.assertError(r, 400)
        self.assertIn("max-query-depth = 40", r.text)

    def test_tree_depth_and_nodes(self):
        leaf = {"type": "AlwaysSuccess", "name": "leaf"}
        self.assertStatus(self.submit("ok", json.loads(nested(3, leaf).replace(
            '"type": "Inverter"', '"type": "Inverter", "name": "i"', 1))), 201)
        r = self.server.request("POST", "/tasks", '{"id": "deep", "tree": ' + nested(6, leaf) + "}",
                                {"Content-Type": "application/json"})
        self.assertError(r, 400)
        self.assertIn("max-tree-depth 5", r.text)
        wide = {"type": "Sequence", "name": "root",
                "children": [{"type": "AlwaysSuccess", "name": f"l{i}"} for i in range(12)]}
        r = self.submit("wide", wide)
        self.assertError(r, 400)
        self.assertIn("max-tree-nodes 12", r.text)
        self.assertEqual(self.server.request("GET", "/tasks/wide").status, 404)


if __name__ == "__main__":
    unittest.main()
