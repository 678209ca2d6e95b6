# SPDX-License-Identifier: MIT
"""Real SPARQL clients against rkgd: SPARQLWrapper (queries in every format, updates) and
rdflib's SPARQLUpdateStore (a Graph backed by the endpoint). Exits 77 (skip) when the
Debian packages python3-sparqlwrapper / python3-rdflib are missing."""
import sys

try:
    import rdflib
    from rdflib.plugins.stores.sparqlstore import SPARQLUpdateStore
    from SPARQLWrapper import CSV, JSON, POST, TSV, XML, SPARQLWrapper
except ImportError as e:
    print("SKIP:", e)
    sys.exit(77)

import unittest

from rkgd_harness import RkgdTest

EX = "http://example.org/"


class SparqlWrapperClient(RkgdTest):
    def test_update_then_query_in_every_format(self):
        w = SPARQLWrapper(self.server.url("/sparql"), updateEndpoint=self.server.url("/sparql"))
        w.setMethod(POST)
        w.setQuery(f"INSERT DATA {{ <{EX}a> <{EX}name> \"Alice\" . <{EX}b> <{EX}name> \"Bob\" }}")
        w.query()
        w = SPARQLWrapper(self.server.url("/sparql"))
        w.setQuery(f"SELECT ?n WHERE {{ ?s <{EX}name> ?n }} ORDER BY ?n")
        w.setReturnFormat(JSON)
        rows = w.query().convert()["results"]["bindings"]
        self.assertEqual([r["n"]["value"] for r in rows], ["Alice", "Bob"])
        w.setReturnFormat(XML)
        doc = w.query().convert()
        self.assertEqual(len(doc.getElementsByTagName("result")), 2)
        w.setReturnFormat(CSV)
        self.assertEqual(w.query().convert().decode(), "n\r\nAlice\r\nBob\r\n")
        w.setReturnFormat(TSV)
        self.assertEqual(w.query().convert().decode(), '?n\n"Alice"\n"Bob"\n')
        w.setQuery(f"ASK {{ <{EX}a> ?p ?o }}")
        w.setReturnFormat(JSON)
        self.assertTrue(w.query().convert()["boolean"])
        w.setQuery(f"CONSTRUCT WHERE {{ ?s <{EX}name> ?n }}")
        w.setReturnFormat("turtle")
        g = rdflib.Graph().parse(data=w.query().convert().decode(), format="turtle")
        self.assertEqual(len(g), 2)


class RdflibStore(RkgdTest):
    def test_graph_over_the_endpoint(self):
        store = SPARQLUpdateStore(self.server.url("/sparql"), self.server.url("/sparql"))
        g = rdflib.Graph(store, identifier=rdflib.URIRef(EX + "g"))
        g.add((rdflib.URIRef(EX + "a"), rdflib.URIRef(EX + "p"), rdflib.Literal(1)))
        g.add((rdflib.URIRef(EX + "a"), rdflib.URIRef(EX + "p"), rdflib.Literal("x", lang="en")))
        self.assertEqual(len(list(g.triples((None, None, None)))), 2)
        rows = list(g.query(f"SELECT ?o WHERE {{ <{EX}a> <{EX}p> ?o }}"))
        self.assertEqual(sorted(str(r[0]) for r in rows), ["1", "x"])
        g.remove((rdflib.URIRef(EX + "a"), rdflib.URIRef(EX + "p"), rdflib.Literal(1)))
        self.assertEqual(len(list(g.triples((None, None, None)))), 1)
        store.close()


if __name__ == "__main__":
    unittest.main()
