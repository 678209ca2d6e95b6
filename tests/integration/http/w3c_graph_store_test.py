# SPDX-License-Identifier: MIT
"""The W3C Graph Store Protocol manifest (indirect graph identification) replayed against
rkgd's /data: each ht:Request is sent as written (its /gsp prefix mapped to /data), and the
status, the Content-Type and (for RDF bodies) the graph up to blank nodes are checked.
Needs rdflib (python3-rdflib) to read the manifest; exits 77 (skip) without it or the suite."""
import sys
import urllib.parse

from w3c_manifest import CNT, HT, MF, headers_of, manifest_entries, rdf_list  # exits 77 without rdflib

import rdflib
from rdflib.compare import isomorphic
from rkgd_harness import Rkgd

STATUS = {"OK": 200, "Created": 201, "NoContent": 204, "NotFound": 404, "BadRequest": 400,
          "MethodNotAllowed": 405, "NotAcceptable": 406, "UnsupportedMediaType": 415}
# Features rkgd leaves out, with the reason.
UNSUPPORTED = {MF.DirectGraphIdentification: "graphs are named with ?graph= only"}


def status_code(node):
    """The number of an hts: status the manifest names; an unknown name is a harness error."""
    name = str(node).rsplit("#", 1)[-1]
    if name not in STATUS:
        raise ValueError(f"status {node} missing from the harness's STATUS table")
    return STATUS[name]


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
        # Every status the manifest allows (a write may answer 200, 201 or 204 where it says so).
        allowed = {status_code(s) for s in g.objects(resp, MF.expectedStatus)}
        if allowed and r.status not in allowed:
            return (f"request {i + 1} {method} {path}: status {r.status}, expected one of "
                    f"{sorted(allowed)}: {r.text[:200]}")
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
    g, entries = manifest_entries("sparql11/graph-store-protocol/manifest-indirect.ttl")
    passed, failed, skipped = 0, 0, 0
    # Each test runs on an empty store of its own.
    for test in entries:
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
        print(("PASS " if not why else "FAIL ") + name + ("" if not why else ": " + why))
        passed += not why
        failed += bool(why)
    print(f"graph store protocol (indirect): {passed} pass, {failed} fail, {skipped} skipped")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
