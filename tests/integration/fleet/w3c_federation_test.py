#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The W3C SPARQL 1.1 federation suites (sparql11/service and sparql11/syntax-fed) against
local endpoints: for each evaluation test, one rkgd per qt:serviceData endpoint is started on
its data, the endpoint IRIs of the query are rewritten to those rkgds' /sparql URLs, and the
query runs on an rkgd holding qt:data with --service-allow naming exactly those URLs. Answers
are compared with the .srx results as multisets of solutions (blank-node labels ignored).
Syntax tests must not be refused as syntax errors (400).

Environment: RKGD, RKG, RKG_W3C_DIR (a folder with sparql11/); exits 77 without the suites.
Known gap, reported and counted, not hidden: SERVICE with a variable endpoint (service5).
"""
import collections
import json
import os
import re
import subprocess
import sys
import tempfile
import urllib.parse
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "http"))
from rkgd_harness import Rkgd  # noqa: E402

NS = "{http://www.w3.org/2005/sparql-results#}"
NOT_IMPLEMENTED = {"service5": "SERVICE with a variable endpoint (SERVICE ?service)"}


def entries(manifest):
    """(name, block) for each ':name rdf:type mf:...Test' block of a W3C manifest."""
    text = open(manifest).read()
    out = []
    for m in re.finditer(r"^:(\S+)\s+rdf:type\s+mf:(\w+)(.*?)\.\s*$(?=\s*(?:^:|\Z))", text,
                         re.S | re.M):
        out.append((m.group(1), m.group(2), m.group(3)))
    return out


def srx(path):
    root = ET.parse(path).getroot()
    rows = collections.Counter()
    for res in root.iter(NS + "result"):
        row = []
        for b in res.findall(NS + "binding"):
            (t,) = list(b)
            kind = t.tag[len(NS):]
            if kind == "bnode":
                row.append((b.get("name"), "bnode", ""))
            elif kind == "uri":
                row.append((b.get("name"), "uri", t.text or ""))
            else:
                lang = t.get("{http://www.w3.org/XML/1998/namespace}lang")
                row.append((b.get("name"), "lit", t.text or "", lang or "",
                            t.get("datatype") or ""))
        rows[tuple(sorted(row))] += 1
    return rows


def json_rows(body):
    rows = collections.Counter()
    for b in json.loads(body)["results"]["bindings"]:
        row = []
        for name, t in b.items():
            if t["type"] == "bnode":
                row.append((name, "bnode", ""))
            elif t["type"] == "uri":
                row.append((name, "uri", t["value"]))
            else:
                dt = t.get("datatype", "")
                if dt == "http://www.w3.org/2001/XMLSchema#string":
                    dt = ""
                row.append((name, "lit", t["value"], t.get("xml:lang", ""), dt))
        rows[tuple(sorted(row))] += 1
    return rows


def robot(work, name, data, allow=()):
    d = os.path.join(work, name)
    os.makedirs(d)
    db = os.path.join(d, "store.db")
    if data:
        subprocess.run([os.environ["RKG"], "load", "--db", db, "--format", "ttl", "--quiet",
                        data], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    flags = ["--no-robot", "--no-kb", "--no-ontology", "--log-level", "warn"]
    for a in allow:
        flags += ["--service-allow", a]
    return Rkgd(*flags, db=db, workdir=d)


def main():
    w3c = os.environ.get("RKG_W3C_DIR", "")
    suite = os.path.join(w3c, "sparql11")
    if not w3c or not os.path.isdir(os.path.join(suite, "service")):
        print("RKG_W3C_DIR unset or without sparql11/service: skipped")
        return 77
    work = tempfile.mkdtemp(prefix="rkg_w3c_fed_")
    passed, failed, skipped = [], [], []
    # syntax-fed: parsed and planned (403: the endpoint <g> is not allowed), never a 400.
    base = os.path.join(suite, "syntax-fed")
    main_robot = robot(work, "syntax", None)
    try:
        for name, kind, block in entries(os.path.join(base, "manifest.ttl")):
            action = re.search(r"mf:action\s+<([^>]+)>", block).group(1)
            q = open(os.path.join(base, action)).read()
            r = main_robot.query(q, accept="application/sparql-results+json", method="POST")
            ok = (r.status != 400) if "Positive" in kind else (r.status == 400)
            (passed if ok else failed).append(("syntax-fed/" + name, "HTTP %d %s" % (
                r.status, r.text[:120])))
    finally:
        main_robot.close()
    base = os.path.join(suite, "service")
    for name, kind, block in entries(os.path.join(base, "manifest.ttl")):
        if name in NOT_IMPLEMENTED:
            skipped.append(("service/" + name, NOT_IMPLEMENTED[name]))
            continue
        query = re.search(r"qt:query\s+<([^>]+)>", block).group(1)
        result = re.search(r"mf:result\s+<([^>]+)>", block).group(1)
        m = re.search(r"mf:action\s*\[\s*qt:query\s+<[^>]+>\s*;\s*qt:data\s+<([^>]+)>", block)
        data = os.path.join(base, m.group(1)) if m else None
        services = re.findall(r"qt:endpoint\s+<([^>]+)>\s*;\s*qt:data\s+<([^>]+)>", block)
        started = []
        try:
            q = open(os.path.join(base, query)).read()
            urls = []
            for i, (endpoint, edata) in enumerate(services):
                # An endpoint may call the others (service3 nests a SERVICE): loopback only.
                r = robot(work, "%s-ep%d" % (name, i), os.path.join(base, edata),
                          allow=["http://127.0.0.1:"])
                started.append(r)
                url = r.url("/sparql")
                urls.append(url)
                q = q.replace("<%s>" % endpoint, "<%s>" % url)
            main_r = robot(work, name, data, allow=urls)
            started.append(main_r)
            r = main_r.query(q, accept="application/sparql-results+json", method="POST")
            if r.status != 200:
                failed.append(("service/" + name, "HTTP %d %s" % (r.status, r.text[:200])))
                continue
            got, want = json_rows(r.body), srx(os.path.join(base, result))
            if got == want:
                passed.append(("service/" + name, ""))
            else:
                failed.append(("service/" + name, "got %s want %s" % (dict(got), dict(want))))
        finally:
            for r in started:
                r.close()
    for n, why in passed:
        print("PASS", n)
    for n, why in skipped:
        print("SKIP", n, "-", why)
    for n, why in failed:
        print("FAIL", n, "-", why)
    print("%d passed, %d failed, %d skipped" % (len(passed), len(failed), len(skipped)))
    import shutil
    shutil.rmtree(work, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
