# SPDX-License-Identifier: MIT
"""SPARQL 1.1 Protocol on /sparql: queries in every format, updates, dataset parameters,
service description, and a 4xx with a message for every malformed request."""
import json
import unittest
import urllib.parse

from rkgd_harness import RkgdTest

DATA = """PREFIX ex: <http://example.org/>
INSERT DATA {
  ex:a ex:name "Alice" ; ex:age 30 .
  ex:b ex:name "Bob" .
  GRAPH ex:g1 { ex:c ex:name "Carol" }
  GRAPH ex:g2 { ex:d ex:name "Dan" }
}"""
NAMES = "SELECT ?n WHERE { ?s <http://example.org/name> ?n } ORDER BY ?n"


class SparqlProtocol(RkgdTest):
    def setUp(self):
        super().setUp()
        self.assertStatus(self.server.update(DATA), 200)

    def names(self, **params):
        r = self.server.query(NAMES, "application/sparql-results+json", **params)
        self.assertStatus(r, 200)
        return [b["n"]["value"] for b in json.loads(r.text)["results"]["bindings"]]

    def test_every_results_format(self):
        s = self.server
        r = s.query(NAMES, "application/sparql-results+json")
        self.assertEqual(r.header("Content-Type"), "application/sparql-results+json")
        self.assertEqual(json.loads(r.text)["head"]["vars"], ["n"])
        r = s.query(NAMES, "application/sparql-results+xml")
        self.assertIn("<literal>Alice</literal>", r.text)
        r = s.query(NAMES, "text/csv")
        self.assertEqual(r.text, "n\r\nAlice\r\nBob\r\n")
        r = s.query(NAMES, "text/tab-separated-values")
        self.assertEqual(r.text, '?n\n"Alice"\n"Bob"\n')
        self.assertEqual(s.query(NAMES, format="csv").text, "n\r\nAlice\r\nBob\r\n")
        r = s.query("ASK { ?s ?p \"Alice\" }", "application/sparql-results+json")
        self.assertTrue(json.loads(r.text)["boolean"])
        r = s.query("CONSTRUCT { ?s <http://x/n> ?n } WHERE { ?s <http://example.org/name> ?n }", "text/turtle")
        self.assertTrue(r.header("Content-Type").startswith("text/turtle"))
        self.assertIn("Alice", r.text)
        for accept in ["application/n-triples", "application/n-quads", "application/trig"]:
            r = s.query("DESCRIBE <http://example.org/a>", accept)
            self.assertStatus(r, 200)
            self.assertIn("30", r.text)
        self.assertError(s.query(NAMES, "image/png"), 406)
        self.assertError(s.query("CONSTRUCT WHERE { ?s ?p ?o }", "text/csv"), 406)

    def test_post_forms_and_direct(self):
        s = self.server
        r = s.query(NAMES, "text/csv", method="POST")
        self.assertEqual(r.text, "n\r\nAlice\r\nBob\r\n")
        r = s.request("POST", "/sparql", NAMES, {"Content-Type": "application/sparql-query", "Accept": "text/csv"})
        self.assertEqual(r.text, "n\r\nAlice\r\nBob\r\n")
        form = urllib.parse.urlencode({"update": "INSERT DATA { <http://example.org/e> <http://example.org/name> \"Eve\" }"})
        self.assertStatus(s.request("POST", "/sparql", form, {"Content-Type": "application/x-www-form-urlencoded"}), 200)
        self.assertEqual(self.names(), ["Alice", "Bob", "Eve"])

    def test_dataset_parameters_and_union(self):
        self.assertEqual(self.names(), ["Alice", "Bob"])
        self.assertEqual(self.names(**{"default-graph-uri": "http://example.org/g1"}), ["Carol"])
        self.assertEqual(self.names(**{"union-default-graph": "true"}), ["Alice", "Bob", "Carol", "Dan"])
        r = self.server.query("SELECT ?g WHERE { GRAPH ?g { ?s ?p ?o } }", "text/csv",
                              **{"named-graph-uri": "http://example.org/g2"})
        self.assertEqual(r.text, "g\r\nhttp://example.org/g2\r\n")

    def test_updates_where_using_and_all_or_nothing(self):
        s = self.server
        r = s.update("PREFIX ex: <http://example.org/> DELETE { ?s ex:age ?a } INSERT { ?s ex:age 31 } WHERE { ?s ex:age ?a }")
        self.assertStatus(r, 200)
        self.assertEqual(s.query("SELECT ?a { ?s <http://example.org/age> ?a }", "text/csv").text, "a\r\n31\r\n")
        r = s.request("POST", "/sparql?using-graph-uri=" + urllib.parse.quote("http://example.org/g1"),
                      "INSERT { ?s <http://example.org/copied> true } WHERE { ?s ?p ?o }",
                      {"Content-Type": "application/sparql-update"})
        self.assertStatus(r, 200)
        r = s.query("SELECT ?s { ?s <http://example.org/copied> true }", "text/csv")
        self.assertEqual(r.text, "s\r\nhttp://example.org/c\r\n")
        before = s.query("SELECT (COUNT(*) AS ?n) { ?s ?p ?o }", "text/csv").text
        r = s.update("INSERT DATA { <http://z> <http://z> 1 } ; DROP GRAPH <http://example.org/missing>")
        self.assertError(r, 500)  # an execution error; the Protocol keeps 400 for malformed requests
        self.assertEqual(s.query("SELECT (COUNT(*) AS ?n) { ?s ?p ?o }", "text/csv").text, before)
        self.assertStatus(s.update("DROP SILENT GRAPH <http://example.org/missing> ; CLEAR GRAPH <http://example.org/g2>"), 200)
        self.assertEqual(self.names(**{"union-default-graph": "true"}), ["Alice", "Bob", "Carol"])

    def test_service_description(self):
        r = self.server.request("GET", "/sparql", headers={"Accept": "text/turtle"})
        self.assertStatus(r, 200)
        self.assertIn("sd:Service", r.text)
        self.assertIn(f"/sparql>", r.text)

    def test_malformed_requests_get_4xx_with_a_message(self):
        s = self.server
        r = s.query("SELECT ?s WHERE { ?s ")
        self.assertError(r, 400)
        self.assertIn("line 1, column", json.loads(r.text)["error"])
        r = s.update("INSERT DATA {\n  <http://a> <http://b> }")
        self.assertError(r, 400)
        self.assertIn("line 2", r.text)
        self.assertError(s.request("GET", "/sparql?query=a&query=b"), 400)
        self.assertError(s.request("GET", "/sparql?update=CLEAR%20ALL"), 400)
        self.assertError(s.request("GET", "/sparql?query=%zz"), 400)
        self.assertError(s.request("POST", "/sparql", "ASK {}", {"Content-Type": "text/plain"}), 415)
        self.assertError(s.request("POST", "/sparql", "ASK {}", {"Content-Type": ""}), 415)
        self.assertError(s.request("POST", "/sparql", "x=1", {"Content-Type": "application/x-www-form-urlencoded"}), 400)
        self.assertError(s.request("PUT", "/sparql", "ASK {}"), 405)
        self.assertError(s.request("GET", "/sparql?query=ASK%7B%7D&default-graph-uri=not%20an%20iri"), 400)
        self.assertError(s.update("LOAD <http://example.org/remote.ttl>"), 403)
        self.assertError(s.update("LOAD <file:///etc/passwd>"), 403)
        self.assertError(s.request("GET", "/nope"), 404)
        # Binary garbage and odd headers do not take the server down.
        self.assertEqual(s.request("POST", "/sparql", b"\xff\xfe\x00garbage",
                                   {"Content-Type": "application/sparql-query"}).status, 400)
        self.assertEqual(s.request("GET", "/sparql?query=ASK%7B%7D", headers={"Accept": ";;;,,q=x"}).status in (200, 406), True)
        self.assertStatus(s.request("GET", "/health"), 200)


if __name__ == "__main__":
    unittest.main()
