#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The fleet test (issue 16): three rkgd robots replicate to one Virtuoso while they run tasks in
the kinematic simulator; Virtuoso is killed (SIGKILL) mid-run and started again after
RKG_FLEET_OUTAGE seconds (default 10; the benchmark variant uses 30), one robot is SIGKILLed
during the outage and restarted on its store. At the end every robot's graphs in Virtuoso must
equal the robot's own as sets of quads, with the same number of quads (none lost, none
duplicated), and a federated query from one robot over SERVICE to Virtuoso returns every robot's
task graphs (an endpoint outside --service-allow gets 403).

Quads are compared after the mapping the shipper applies (graph = prefix + local graph IRI) and
with literals compared by value where Virtuoso keeps the value, not the lexical form (integers,
decimals, doubles, dateTimes, booleans). Blank nodes are sent as skolem IRIs whose local id
SPARQL does not show: quads with a blank node (or its skolem IRI) are compared by count per
graph and predicate, every other quad exactly.

Environment: RKGD, RKG (binaries); RKG_FLEET_OUTAGE, RKG_FLEET_RUN (seconds of task submission,
default 40). Exits 77 (skipped) when virtuoso-t or isql-vt is not installed.
"""
import collections
import datetime
import decimal
import json
import os
import signal
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.parse
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "http"))
import virtuoso  # noqa: E402
from rkgd_harness import Rkgd  # noqa: E402

XSD = "http://www.w3.org/2001/XMLSchema#"
GENID = ".well-known/genid/"
TASK = os.path.join(HERE, "..", "..", "..", "ontology", "tasks", "grasp_marker_pen.json")


def log(msg):
    print("[%s] %s" % (time.strftime("%H:%M:%S"), msg), flush=True)


def canonical(term):
    """A SPARQL JSON results term as a comparable tuple."""
    t = term["type"]
    v = term["value"]
    if t == "uri":
        return ("iri", "BNODE" if GENID in v else v)
    if t == "bnode":
        return ("iri", "BNODE")
    lang = term.get("xml:lang")
    if lang:
        return ("lit", v, "@" + lang.lower())
    dt = term.get("datatype", XSD + "string")
    try:
        if dt in (XSD + "integer", XSD + "int", XSD + "long"):
            return ("lit", str(int(v)), XSD + "integer")
        if dt == XSD + "decimal":
            return ("lit", str(decimal.Decimal(v).normalize()), dt)
        if dt in (XSD + "double", XSD + "float"):
            return ("lit", repr(float(v)), XSD + "double")
        if dt == XSD + "boolean":
            return ("lit", str(v in ("true", "1")), dt)
        if dt == XSD + "dateTime":
            s = v.replace("Z", "+00:00")
            d = datetime.datetime.fromisoformat(s) if "." not in s else _iso_frac(s)
            if d.tzinfo is not None:
                d = d.astimezone(datetime.timezone.utc)
            return ("lit", d.isoformat(timespec="microseconds"), dt)
    except (ValueError, decimal.InvalidOperation):
        pass
    return ("lit", v, dt)


def _iso_frac(s):
    # Python < 3.11 takes 3 or 6 fractional digits only.
    head, frac = s.split(".", 1)
    digits = "".join(ch for ch in frac if ch.isdigit())
    rest = frac[len(digits):]
    return datetime.datetime.fromisoformat(head + "." + (digits + "000000")[:6] + rest)


def split_quads(rows, graph_of):
    """(exact set, Counter of blank-node quads per (graph, predicate), number of quads)."""
    exact, blank, n = set(), collections.Counter(), 0
    for r in rows:
        g = graph_of(r)
        s, p, o = canonical(r["s"]), canonical(r["p"]), canonical(r["o"])
        n += 1
        if s == ("iri", "BNODE") or o == ("iri", "BNODE"):
            blank[(g, p)] += 1
        else:
            exact.add((g, s, p, o))
    return exact, blank, n


def robot_quads(robot, prefix):
    q = ("SELECT ?g ?s ?p ?o WHERE { { GRAPH ?g { ?s ?p ?o } } UNION { ?s ?p ?o } }")
    r = robot.query(q, accept="application/sparql-results+json", method="POST")
    assert r.status == 200, r.text
    rows = json.loads(r.body)["results"]["bindings"]
    return split_quads(rows, lambda b: prefix + (b["g"]["value"] if "g" in b else "default"))


def upstream_quads(virt, prefix):
    q = ("SELECT ?g ?s ?p ?o WHERE { GRAPH ?g { ?s ?p ?o } FILTER(STRSTARTS(STR(?g), \"%s\")) }"
         % prefix)
    rows = json.loads(virt.query(q, accept="application/sparql-results+json",
                                 timeout=300))["results"]["bindings"]
    return split_quads(rows, lambda b: b["g"]["value"])


def metric(robot, name):
    r = robot.request("GET", "/metrics", timeout=10)
    for line in r.text.splitlines():
        if line.startswith(name + " "):
            return float(line.split()[1])
    return None


class Submitter(threading.Thread):
    """Submits tasks to one robot back to back until told to stop (robot may be restarted)."""

    def __init__(self, name, robot_ref, task):
        super().__init__(daemon=True)
        self.name_ = name
        self.robot_ref = robot_ref
        self.task = task
        self.stop_flag = threading.Event()
        self.submitted = []
        self.errors = 0

    def run(self):
        i = 0
        while not self.stop_flag.is_set():
            robot = self.robot_ref[0]
            i += 1
            body = dict(self.task)
            body["id"] = "%s_task_%d" % (self.name_, i)
            try:
                r = robot.request("POST", "/tasks", json.dumps(body),
                                  {"Content-Type": "application/json"}, timeout=10)
                if r.status not in (200, 201, 202):
                    self.errors += 1
                    time.sleep(0.5)
                    continue
                self.submitted.append(body["id"])
                # wait for it to end before the next one (a robot runs one task at a time)
                while not self.stop_flag.is_set():
                    s = robot.request("GET", "/tasks/" + body["id"], timeout=10)
                    if s.status != 200 or json.loads(s.body).get("state") not in (
                            "Submitted", "Queued", "Pending", "Executing", "Specifying"):
                        break
                    time.sleep(0.3)
            except (OSError, ValueError):
                self.errors += 1  # the robot is being restarted
                time.sleep(0.5)


def main():
    if not virtuoso.available():
        print("virtuoso-t / isql-vt not installed: skipped")
        return 77
    outage = float(os.environ.get("RKG_FLEET_OUTAGE", "10"))
    run_for = float(os.environ.get("RKG_FLEET_RUN", "40"))
    with open(TASK) as f:
        task = json.load(f)
    task.pop("id", None)
    work = tempfile.mkdtemp(prefix="rkg_fleet_")
    virt = virtuoso.Virtuoso(os.path.join(work, "virtuoso"))
    robots, submitters = [], []
    ok = False
    try:
        log("virtuoso up in %.1f s on %s" % (virt.start(), virt.url))
        prefixes = ["http://fleet.test/robot%d/" % i for i in range(3)]
        for i in range(3):
            d = os.path.join(work, "robot%d" % i)
            os.makedirs(d)
            robots.append([Rkgd("--sim", "kinematic", "--sim-speed", "2", "--no-kb",
                                "--upstream", virt.url, "--upstream-graph-prefix", prefixes[i],
                                "--realtime-priority", "0", "--service-allow", virt.url,
                                workdir=d)])
        for i in range(3):
            s = Submitter("robot%d" % i, robots[i], task)
            s.start()
            submitters.append(s)
        t0 = time.time()
        time.sleep(min(10, run_for / 4))
        log("killing virtuoso for %.0f s" % outage)
        virt.kill()
        time.sleep(outage / 2)
        log("SIGKILL robot1 and restart it")
        r1 = robots[1][0]
        r1.stop(sig=signal.SIGKILL)
        robots[1][0] = Rkgd(*r1.flags, db=r1.db, workdir=r1.dir)
        time.sleep(outage / 2)
        pending = [metric(r[0], "rkg_outbox_pending_rows") for r in robots]
        log("outbox rows pending at the end of the outage: %s" % pending)
        assert any(p and p > 0 for p in pending), "nothing piled up during the outage"
        log("virtuoso back after %.1f s" % virt.start())
        t_back = time.time()
        while time.time() - t0 < run_for:
            time.sleep(1)
        for s in submitters:
            s.stop_flag.set()
        for s in submitters:
            s.join(timeout=60)
        # let running tasks end, then wait for every outbox to drain
        deadline = time.time() + 180
        while time.time() < deadline:
            rows = [metric(r[0], "rkg_outbox_pending_rows") for r in robots]
            running = [metric(r[0], "rkg_executor_running") for r in robots]
            if all(x == 0 for x in rows) and all(x == 0 for x in running):
                break
            time.sleep(0.5)
        else:
            raise AssertionError("outboxes did not drain: rows %s, running %s" % (rows, running))
        log("drained %.1f s after virtuoso came back" % (time.time() - t_back))
        # wait a moment and check again: nothing committed after the last look
        time.sleep(1)
        assert all(metric(r[0], "rkg_outbox_pending_rows") == 0 for r in robots)
        total = 0
        for i, ref in enumerate(robots):
            robot = ref[0]
            local = robot_quads(robot, prefixes[i])
            up = upstream_quads(virt, prefixes[i])
            lost = local[0] - up[0]
            extra = up[0] - local[0]
            assert not lost and not extra, "robot%d: %d quads lost, %d extra; e.g. lost %s extra %s" % (
                i, len(lost), len(extra), sorted(lost)[:3], sorted(extra)[:3])
            assert local[1] == up[1], "robot%d: blank-node quads differ: %s" % (
                i, (local[1] - up[1]) + (up[1] - local[1]))
            assert local[2] == up[2], "robot%d: %d quads here, %d upstream" % (i, local[2], up[2])
            sent = metric(robot, "rkg_upstream_sent_quads_total")
            log("robot%d: %d quads equal in virtuoso (%d tasks submitted, %d blank-node quads); "
                "sent since its last start %d, failed requests %d" % (
                    i, local[2], len(submitters[i].submitted), sum(local[1].values()), sent,
                    metric(robot, "rkg_upstream_failed_requests_total")))
            total += local[2]
        # Federation: robot0 asks Virtuoso, over SERVICE, for every robot's task graphs.
        want = set()
        for i, ref in enumerate(robots):
            r = ref[0].query("SELECT DISTINCT ?g WHERE { GRAPH ?g { ?s ?p ?o } "
                             "FILTER(CONTAINS(STR(?g), \"/graph/task/\")) }",
                             accept="application/sparql-results+json", method="POST")
            want |= {prefixes[i] + b["g"]["value"]
                     for b in json.loads(r.body)["results"]["bindings"]}
        fed = ("SELECT DISTINCT ?g WHERE { SERVICE <%s> { GRAPH ?g { ?s ?p ?o } "
               "FILTER(STRSTARTS(STR(?g), \"http://fleet.test/robot\") && "
               "CONTAINS(STR(?g), \"/graph/task/\")) } }" % virt.url)
        r = robots[0][0].query(fed, accept="application/sparql-results+json", method="POST")
        assert r.status == 200, r.text
        got = {b["g"]["value"] for b in json.loads(r.body)["results"]["bindings"]}
        assert got == want and len(want) >= 3, (sorted(got), sorted(want))
        log("federated query from robot0 over SERVICE: the %d task graphs of 3 robots" % len(got))
        # Any endpoint outside --service-allow: 403, nothing sent.
        r = robots[0][0].query("SELECT * WHERE { SERVICE <http://127.0.0.1:9/sparql> { ?s ?p ?o } }",
                               method="POST")
        assert r.status == 403, (r.status, r.text)
        # at least one task a robot (three each here; a slower machine may get fewer)
        assert all(len(s.submitted) >= 1 for s in submitters), [len(s.submitted) for s in submitters]
        assert metric(robots[0][0], "rkg_upstream_failed_requests_total") > 0, \
            "the outage was not seen"
        log("ok: %d quads of 3 robots equal upstream" % total)
        ok = True
    finally:
        for s in submitters:
            s.stop_flag.set()
        for ref in robots:
            alive = ref[0].proc is not None and ref[0].proc.poll() is None
            if not ok or not alive:
                sys.stderr.write(ref[0].log_text()[-3000:])
            ref[0].close()
        virt.stop()
        if ok:
            import shutil
            shutil.rmtree(work, ignore_errors=True)
        else:
            log("kept %s" % work)
    return 0


if __name__ == "__main__":
    sys.exit(main())
