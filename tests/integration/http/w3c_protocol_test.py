# SPDX-License-Identifier: MIT
"""The W3C SPARQL 1.1 Protocol manifest replayed against rkgd's /sparql: per test a fresh
store gets the test's ut:graphData (through the Graph Store Protocol), then each ht:Request
is sent as written (its /sparql/ prefix mapped to /sparql) and the status class, a boolean
answer, and the answer's format (boolean / tabular / RDF) are checked. Needs rdflib; exits
77 (skip) without it or the suite."""
import json
import sys
import urllib.parse

from w3c_manifest import CNT, HT, MF, headers_of, manifest_entries, rdf_list  # exits 77 without rdflib

import rdflib
from rdflib.namespace import RDFS
from rkgd_harness import Rkgd

UT = rdflib.Namespace("http://www.w3.org/2009/sparql/tests/test-update#")
HTS = "http://www.w3.org/2011/http-statusCodes#StatusCode"
RDF_TYPES = ("text/turtle", "application/n-triples", "application/n-quads", "application/trig",
             "application/rdf+xml")


def check_answer(g, resp, r):
    ctype = (r.header("Content-Type") or "").split(";")[0].strip()
    fmt = g.value(resp, MF.expectedFormat)
    boolean = g.value(resp, MF.expectedBoolean)
    if fmt is not None:
        fmt = str(fmt)
        if fmt == "RDF" and ctype not in RDF_TYPES:
            return f"expected an RDF graph, got {ctype}"
        if fmt in ("boolean", "tabular") and "sparql-results" not in ctype and ctype not in (
                "text/csv", "text/tab-separated-values", "application/json", "application/xml"):
            return f"expected SPARQL results, got {ctype}"
    if boolean is not None:
        want = str(boolean) == "true"
        if "json" in ctype:
            got = json.loads(r.text).get("boolean")
        elif "xml" in ctype:
            got = True if "<boolean>true</boolean>" in r.text else False if "<boolean>false</boolean>" in r.text else None
        else:
            got = r.text.strip().endswith("true") if r.text.strip().endswith(("true", "false")) else None
        if got != want:
            return f"expected boolean {want}, got {r.text[:200]}"
    return ""


def run_test(server, g, test):
    for gd in g.objects(test, UT.graphData):
        f = str(g.value(gd, UT.graph))
        name = str(g.value(gd, RDFS.label))
        with open(urllib.parse.urlparse(f).path, "rb") as fh:
            r = server.request("PUT", "/data?graph=" + urllib.parse.quote(name, safe=""), fh.read(),
                               {"Content-Type": "application/n-triples"})
        if r.status not in (201, 204):
            return f"loading {name}: {r.status} {r.text}"
    for i, req in enumerate(rdf_list(g, g.value(g.value(test, MF.action), HT.requests))):
        method = str(g.value(req, HT.methodName))
        path = str(g.value(req, HT.absolutePath))
        path = "/sparql" + path[len("/sparql/"):] if path.startswith("/sparql/") else path
        hdrs = headers_of(g, req)
        b = g.value(req, HT.body)
        body = None
        if b is not None:
            chars = g.value(b, CNT.chars)
            enc = str(g.value(b, CNT.characterEncoding) or "UTF-8")
            body = str(chars).encode("iso-8859-1" if enc.upper() != "UTF-8" else "utf-8", "replace")
        if body is not None and "content-type" not in hdrs:
            hdrs["content-type"] = ""  # urllib would add a form type the test means to leave out
        r = server.request(method, path, body, hdrs)
        resp = g.value(req, HT.resp)
        classes = {int(str(s)[len(HTS):len(HTS) + 1]) for s in g.objects(resp, MF.expectedStatus)
                   if str(s).startswith(HTS)}
        if classes and r.status // 100 not in classes:
            return f"request {i + 1} {method} {path[:80]}: status {r.status}, expected {sorted(classes)}xx: {r.text[:200]}"
        if r.status // 100 == 2:
            why = check_answer(g, resp, r)
            if why:
                return f"request {i + 1}: {why}"
    return ""


def main():
    g, entries = manifest_entries("sparql11/protocol/manifest.ttl")
    passed, failed = 0, 0
    for test in entries:
        name = str(test).rsplit("#", 1)[-1]
        server = Rkgd()
        try:
            why = run_test(server, g, test)
        except OSError as e:
            why = repr(e)
        finally:
            server.close()
        print(("PASS " if not why else "FAIL ") + name + ("" if not why else ": " + why))
        passed += not why
        failed += bool(why)
    print(f"SPARQL protocol: {passed} pass, {failed} fail")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
