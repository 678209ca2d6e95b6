# SPDX-License-Identifier: MIT
"""Graph Store HTTP Protocol on /data: round trips in every syntax and the required statuses."""
import unittest
import urllib.parse

from rkgd_harness import RkgdTest

G = "/data?graph=" + urllib.parse.quote("http://example.org/g", safe="")
TTL = "@prefix ex: <http://example.org/> .\nex:a ex:p 1, 2 ; ex:q \"h\u00e9\"@fr .\n"


class GraphStore(RkgdTest):
    def test_put_get_round_trip_in_every_syntax(self):
        self.assertStatus(self.server.request("PUT", G, TTL, {"Content-Type": "text/turtle"}), 201)
        for accept, marker in [("text/turtle", "<http://example.org/a>"),
                               ("application/n-triples", "<http://example.org/a> <http://example.org/p>"),
                               ("application/n-quads", "<http://example.org/g> ."),
                               ("application/trig", "<http://example.org/g>")]:
            r = self.server.request("GET", G, headers={"Accept": accept})
            self.assertStatus(r, 200)
            self.assertTrue(r.header("Content-Type").startswith(accept), r.header("Content-Type"))
            self.assertIn(marker, r.text)
            self.assertIn("h\u00e9", r.text)
        # What came out goes back in: a PUT of the N-Triples answer leaves the same graph.
        nt = self.server.request("GET", G, headers={"Accept": "application/n-triples"}).text
        self.assertStatus(self.server.request("PUT", G, nt, {"Content-Type": "application/n-triples"}), 204)
        again = self.server.request("GET", G, headers={"Accept": "application/n-triples"}).text
        self.assertEqual(sorted(nt.splitlines()), sorted(again.splitlines()))
        self.assertEqual(len(again.splitlines()), 3)

    def test_multipart_post_adds_every_part(self):
        """Graph Store Protocol 5.5: a POST of multipart/form-data adds each part's RDF (its
        Content-Type, else its file name's extension) to the graph, in one transaction."""
        b = "a6fe4cd636164618814be9f8d3d1a0de"
        parts = [("lastName.ttl", "text/turtle; charset=utf-8",
                  "@prefix foaf: <http://xmlns.com/foaf/0.1/> .\n"
                  "<http://ex/p1> foaf:familyName \"Doe\" ; foaf:knows [ foaf:name \"x\" ] .\n"),
                 ("first.nt", "", "<http://ex/p1> <http://xmlns.com/foaf/0.1/givenName> \"Jane\" .\n")]
        body = "".join(f"--{b}\r\nContent-Disposition: form-data; name=\"{n}\"; filename=\"{n}\"\r\n"
                       + (f"Content-Type: {t}\r\n" if t else "") + f"\r\n{c}\r\n" for n, t, c in parts)
        body += f"--{b}--\r\n"
        mp = {"Content-Type": f"multipart/form-data; boundary={b}"}
        s = self.server
        self.assertStatus(s.request("POST", G, body, mp), 201)
        nt = s.request("GET", G, headers={"Accept": "application/n-triples"}).text
        self.assertIn('<http://xmlns.com/foaf/0.1/familyName> "Doe"', nt)
        self.assertIn('<http://xmlns.com/foaf/0.1/givenName> "Jane"', nt)
        self.assertEqual(len(nt.splitlines()), 4)
        self.assertStatus(s.request("POST", G, body, mp), 204)  # the blank node is a new one
        self.assertEqual(len(s.request("GET", G, headers={"Accept": "application/n-triples"}).text.splitlines()), 6)
        # PUT takes one document; an untyped part without an RDF file name; bad RDF in a part.
        self.assertError(s.request("PUT", G, body, mp), 415)
        untyped = body.replace('filename="first.nt"', 'filename="first.txt"')
        self.assertError(s.request("POST", G, untyped, mp), 415)
        bad = body.replace('"Jane" .', '"Jane"')
        self.assertError(s.request("POST", G, bad, mp), 400)
        self.assertEqual(len(s.request("GET", G, headers={"Accept": "application/n-triples"}).text.splitlines()), 6)

    def test_status_codes(self):
        s = self.server
        self.assertError(s.request("GET", G), 404)
        self.assertError(s.request("DELETE", G), 404)
        self.assertStatus(s.request("POST", G, "<http://a> <http://b> <http://c> .",
                                    {"Content-Type": "application/n-triples"}), 201)
        self.assertStatus(s.request("POST", G, "<http://a> <http://b> <http://d> .",
                                    {"Content-Type": "application/n-triples"}), 204)
        self.assertEqual(len(s.request("GET", G, headers={"Accept": "application/n-triples"}).text.splitlines()), 2)
        head = s.request("HEAD", G, headers={"Accept": "text/turtle"})
        self.assertStatus(head, 200)
        self.assertEqual(head.body, b"")
        self.assertError(s.request("GET", G, headers={"Accept": "image/png"}), 406)
        self.assertError(s.request("PUT", G, "x", {"Content-Type": "application/pdf"}), 415)
        bad = s.request("PUT", G, "<http://a> <http://b> .", {"Content-Type": "text/turtle"})
        self.assertError(bad, 400)
        self.assertIn("line 1", bad.text)
        self.assertError(s.request("GET", "/data"), 400)
        self.assertError(s.request("GET", "/data?graph=relative"), 400)
        self.assertError(s.request("GET", "/data?graph=http://a&default"), 400)
        r = s.request("PATCH", G)
        self.assertError(r, 405)
        self.assertIn("GET", r.header("Allow"))
        self.assertStatus(s.request("DELETE", G), 204)
        self.assertError(s.request("GET", G), 404)

    def test_default_graph_and_quad_bodies(self):
        s = self.server
        # A TriG body PUT into one graph: every statement lands in the target graph.
        trig = "<http://x/g1> { <http://a> <http://b> 1 . } <http://a> <http://b> 2 ."
        self.assertStatus(s.request("PUT", "/data?default", trig, {"Content-Type": "application/trig"}), 204)
        r = s.request("GET", "/data?default", headers={"Accept": "application/n-quads"})
        self.assertEqual(len(r.text.splitlines()), 2, r.text)
        self.assertNotIn("http://x/g1", r.text)
        self.assertStatus(s.request("DELETE", "/data?default"), 204)
        self.assertEqual(s.request("GET", "/data?default", headers={"Accept": "application/n-triples"}).text, "")

    def test_large_graph_streams(self):
        lines = "".join(f"<http://s/{i}> <http://p> \"{i}\" .\n" for i in range(50000))
        self.assertStatus(self.server.request("PUT", G, lines, {"Content-Type": "application/n-triples"}), 201)
        r = self.server.request("GET", G, headers={"Accept": "application/n-triples"})
        self.assertEqual(r.header("Transfer-Encoding"), "chunked")
        self.assertEqual(len(r.text.splitlines()), 50000)


if __name__ == "__main__":
    unittest.main()
