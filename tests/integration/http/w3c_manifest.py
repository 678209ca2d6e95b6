# SPDX-License-Identifier: MIT
"""What the replays of the W3C protocol manifests share: rdflib (the script exits 77, skip,
without it), the suite's folder (RKG_W3C_DIR), the manifest vocabularies, and reading a
manifest's entries and its ht: request and response descriptions."""
import os
import sys

try:
    import rdflib
    from rdflib.namespace import RDF
except ImportError as e:
    print("SKIP:", e)
    sys.exit(77)

SUITE = os.environ.get("RKG_W3C_DIR", os.path.join(os.path.dirname(__file__), "../../../../shared/w3c"))
MF = rdflib.Namespace("http://www.w3.org/2001/sw/DataAccess/tests/test-manifest#")
HT = rdflib.Namespace("http://www.w3.org/2011/http#")
CNT = rdflib.Namespace("http://www.w3.org/2011/content#")


def rdf_list(g, head):
    return list(rdflib.collection.Collection(g, head)) if head else []


def headers_of(g, node):
    """The ht:headers of a request or response, by lower-case field name."""
    return {str(g.value(h, HT.fieldName)).lower(): str(g.value(h, HT.fieldValue))
            for h in rdf_list(g, g.value(node, HT.headers))}


def manifest_entries(relative):
    """The manifest at RKG_W3C_DIR/relative and its entries, in order; without the suite the
    script exits 77 (skip) with a line naming RKG_W3C_DIR."""
    path = os.path.join(SUITE, relative)
    if not os.path.exists(path):
        print(f"SKIP: no W3C suite at {path}; set RKG_W3C_DIR to the folder holding sparql11/")
        sys.exit(77)
    g = rdflib.Graph().parse(path, format="turtle")
    manifest = next(g.subjects(RDF.type, MF.Manifest))
    return g, rdf_list(g, g.value(manifest, MF.entries))
