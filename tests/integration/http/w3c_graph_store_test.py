# SPDX-License-Identifier: MIT
"""The W3C Graph Store Protocol manifest (indirect graph identification) replayed against
rkgd's /data: each ht:Request is sent as written (its /gsp prefix mapped to /data), and the
status, the Content-Type and (for RDF bodies) the graph up to blank nodes are checked.
Needs rdflib (python3-rdflib) to read the manifest; exits 77 (skip) without it or the suite."""
import os
import sys
import urllib.parse

try:
    import rdflib
    from rdflib.compare import isomorphic
    from rdflib.namespace import RDF
except ImportError as e:
    print("SKIP:", e)
    sys.exit(77)

from rkgd_harness import Rkgd

SUITE = os.environ.get("RKG_W3C_DIR", os.path.join(os.path.dirname(__file__), "../../../../shared/w3c"))
MANIFEST = os.path.join(SUITE, "sparql11/graph-store-protocol/manifest-indirect.ttl")
MF = rdflib.Namespace("http://www.w3.org/2001/sw/DataAccess/tests/test-manifest#")
HT = rdflib.Namespace("http://www.w3.org/2011/http#")
CNT = rdflib.Namespace("http://www.w3.org/2011/content#")
STATUS = {"OK": 200, "Created": 201, "NoContent": 204, "NotFound": 404, "BadRequest": 400,
          "MethodNotAllowed": 405, "NotAcceptable": 406, "UnsupportedMediaType": 415}
# Features rkgd leaves out, with the reason.
UNSUPPORTED = {MF.DirectGraphIdentification: "graphs are named with ?graph= only"}


def rdf_list(g, head):
    return list(rdflib.collection.Collection(g, head)) if head else []


def headers_of(g, node):
    return {str(g.value(h, HT.fieldName)).lower(): str(g.value(h, HT.fieldValue))
            for h in rdf_list(g, g.value(node, HT.headers))}


def body_of(g, node):
    b = g.value(node, HT.body)
    return None if b is None else str(g.value(b, CNT.chars))


def run_test(server, g, test):
    reqs = rdf_list(g, g.value(g.value(test, MF.action), HT.requests))
    location = None
    for i, req in enumerate(reqs):
        method = str(g.value(req, HT.methodName))
        path = str(g.value(req, HT.absolutePath)).replace("/gsp", "/data", 1)
        if location is not None:
            path = path.replace("$LOCATION$", urllib.parse.quote(location, safe=""))
        hdrs = headers_of(g, req)
        body = body_of(g, req)
        if body is not None and "content-type" not in hdrs:
            hdrs["content-type"] = "text/turtle"
        r = server.request(method, path, body.encode() if body is not None else None, hdrs)
        resp = g.value(req, HT.resp)
        want = STATUS.get(str(g.value(resp, MF.expectedStatus)).rsplit("#", 1)[-1])
        # The protocol allows 200 OK or 204 No Content for a successful write or delete.
        if want in (200, 204) and method != "GET" and method != "HEAD" and r.status in (200, 204):
            want = r.status
        if want and r.status != want:
            return f"request {i + 1} {method} {path}: status {r.status}, expected {want}: {r.text[:200]}"
        if g.value(resp, MF.expectedLocation) is not None:
            location = r.header("Location")
            if not location:
                return f"request {i + 1}: no Location header"
        want_type = headers_of(g, resp).get("content-type")
        got_type = (r.header("Content-Type") or "").split(";")[0].strip()
        if want_type and got_type != want_type.split(";")[0].strip():
            return f"request {i + 1}: Content-Type {got_type}, expected {want_type}"
        want_body = body_of(g, resp)
        if want_body is not None and method != "HEAD":
            base = urllib.parse.unquote(path.split("graph=", 1)[1]) if "graph=" in path else "http://localhost/data"
            fmt = "nt" if got_type == "application/n-triples" else "turtle"
            expected = rdflib.Graph().parse(data=want_body, format="turtle", publicID=base)
            actual = rdflib.Graph().parse(data=r.text, format=fmt, publicID=base)
            if not isomorphic(expected, actual):
                return f"request {i + 1}: graph differs:\n{r.text}"
    return ""


def main():
    if not os.path.exists(MANIFEST):
        print(f"SKIP: no W3C suite at {MANIFEST}; set RKG_W3C_DIR to the folder holding sparql11/")
        return 77
    g = rdflib.Graph().parse(MANIFEST, format="turtle")
    manifest = next(g.subjects(RDF.type, MF.Manifest))
    passed, failed, skipped, xfailed = 0, 0, 0, 0
    # Each test runs on an empty store. Two tests (post_get_post_get_indirect,
    # head_existing_indirect) expect their first write to find the graph an earlier test made
    # (200, where a new graph must be 201), yet put_get_uri_pct_encoded_indirect expects that
    # same graph to be new: no single order satisfies all, so those two are expected failures.
    expected_failures = {"post_get_post_get_indirect", "head_existing_indirect"}
    for test in rdf_list(g, g.value(manifest, MF.entries)):
        server = Rkgd()
        name = str(test).rsplit("#", 1)[-1]
        try:
            reason = next((UNSUPPORTED[r] for r in g.objects(test, MF.requires) if r in UNSUPPORTED), None)
            if reason:
                skipped += 1
                print(f"SKIP {name}: {reason}")
                continue
            why = run_test(server, g, test)
        except OSError as e:
            why = repr(e)
        finally:
            server.close()
        if why and name in expected_failures:
            print(f"XFAIL {name}: {why}")
            xfailed += 1
            continue
        print(("PASS " if not why else "FAIL ") + name + ("" if not why else ": " + why))
        passed += not why
        failed += bool(why)
    print(f"graph store protocol (indirect): {passed} pass, {failed} fail, {xfailed} expected "
          f"failures, {skipped} skipped")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
