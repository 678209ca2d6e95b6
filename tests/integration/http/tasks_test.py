# SPDX-License-Identifier: MIT
"""REST tasks against a real rkgd: submit, watch the history grow over SPARQL while the task
runs, the latest status of every node of a robot task while it runs, status, events (SSE),
cancel, and errors (400 for a bad tree, 404, tokens)."""
import json
import time
import unittest

from rkgd_harness import RkgdTest

KGS = "https://w3id.org/rkg/kgs#"
COUNT = f"SELECT (COUNT(*) AS ?n) WHERE {{ ?e <{KGS}hasStatus> ?s }}"


def task(task_id, cycles, rate):
    return json.dumps({"id": task_id, "tickRate": rate, "tree": {
        "type": "Repeat", "params": {"numCycles": cycles},
        "children": [{"type": "Sequence", "children": [
            {"type": "AlwaysSuccess"}, {"type": "AlwaysSuccess"}]}]}})


def count_events(server):
    r = server.query(COUNT, "text/csv", **{"union-default-graph": "true"})
    return int(r.text.split()[-1])


class Tasks(RkgdTest):
    def submit(self, body, ctype="application/json"):
        return self.server.request("POST", "/tasks", body, {"Content-Type": ctype})

    def state(self, task_id):
        return json.loads(self.server.request("GET", f"/tasks/{task_id}").text)["state"]

    def test_history_grows_while_running_and_ends_in_the_knowledge_base(self):
        r = self.submit(task("walk", 40, 20))
        self.assertEqual(r.status, 201, r.text)
        self.assertEqual(r.header("Location"), "/tasks/walk")
        seen = []
        deadline = time.time() + 30
        while time.time() < deadline:
            seen.append(count_events(self.server))
            if self.state("walk") in ("Succeeded", "Failed"):
                break
            time.sleep(0.2)
        self.assertEqual(self.state("walk"), "Succeeded")
        self.assertGreater(len(set(seen)), 2, f"the history did not grow while running: {seen}")
        summary = json.loads(self.server.request("GET", "/tasks/walk").text)
        self.assertIn("knowledgeGraph", summary)
        kb = self.server.query(f"ASK {{ GRAPH <{summary['knowledgeGraph']}> {{ ?s ?p ?o }} }}",
                               "application/sparql-results+json")
        self.assertIn("true", kb.text)
        listed = json.loads(self.server.request("GET", "/tasks").text)
        self.assertIn("walk", [t["id"] for t in listed])
        events = self.server.request("GET", "/tasks/walk/events", timeout=10)
        self.assertEqual(events.header("Content-Type"), "text/event-stream")
        self.assertIn("event: state", events.text)
        self.assertIn('"Succeeded"', events.text)
        # /metrics: every tick's events committed, and their tick-to-commit quantiles in order.
        text = self.server.request("GET", "/metrics").text

        def metric(name):
            return float(next(l for l in text.splitlines() if l.startswith(name + " ")).split()[1])

        self.assertGreaterEqual(metric("rkg_executor_tick_batches_total"), 40)
        q = [metric(f'rkg_executor_tick_to_commit_seconds{{quantile="{x}"}}') for x in ("0.5", "0.99", "1")]
        self.assertGreater(q[0], 0)
        self.assertLessEqual(q[0], q[1])
        self.assertLessEqual(q[1], q[2])
        self.assertLess(q[2], 30)

    def test_cancel_a_running_task(self):
        self.assertEqual(self.submit(task("long", -1, 10)).status, 201)
        deadline = time.time() + 20
        while self.state("long") != "Executing" and time.time() < deadline:
            time.sleep(0.1)
        r = self.server.request("POST", "/tasks/long/cancel")
        self.assertEqual(r.status, 200, r.text)
        while self.state("long") == "Executing" and time.time() < deadline:
            time.sleep(0.1)
        self.assertEqual(self.state("long"), "Cancelled")

    def test_errors(self):
        r = self.submit(json.dumps({"tree": {"type": "NoSuchNode"}}))
        self.assertError(r, 400)
        self.assertIn("NoSuchNode", r.text)
        self.assertError(self.submit("{not json"), 400)
        self.assertError(self.server.request("GET", "/tasks/nope"), 404)
        self.assertError(self.server.request("POST", "/tasks/nope/cancel"), 404)
        self.assertEqual(json.loads(self.server.request("GET", "/tasks").text), [])


# The latest status of every node: per abstract node, the status of its newest tick instance
# (by sem:hasTimeStamp; kgs:tickIndex breaks ties within a millisecond).
LATEST = """
PREFIX kgs: <https://w3id.org/rkg/kgs#>
PREFIX sem: <http://semanticweb.cs.vu.nl/2009/11/sem/>
SELECT ?node ?status WHERE {{ GRAPH <{graph}> {{
  ?node sem:hasSubEvent ?e . ?e sem:hasTimeStamp ?t ; kgs:tickIndex ?i ; kgs:hasStatus ?status .
  FILTER NOT EXISTS {{ ?node sem:hasSubEvent ?e2 . ?e2 sem:hasTimeStamp ?t2 ; kgs:tickIndex ?i2 .
                      FILTER(?t2 > ?t || (?t2 = ?t && ?i2 > ?i)) }} }} }}"""

PEN = {"id": "pen", "scene": "marker_pen.json", "tree": {
    "type": "Sequence", "name": "grasp_pen", "children": [
        {"type": "Parallel", "name": "align", "children": [
            {"type": "Servo", "name": "slot_on_axis",
             "params": {"constraint": "par", "points": "gripper.slot pen.axis"}},
            {"type": "Servo", "name": "point_on_pen",
             "params": {"constraint": "p2p", "points": "gripper.grasp_point pen.centroid"}}]},
        {"type": "Approach", "name": "approach", "params": {"object": "pen"}},
        {"type": "Grasp", "name": "grasp"},
        {"type": "Retreat", "name": "lift"}]}}
PEN_NODES = {"grasp_pen", "align", "slot_on_axis", "point_on_pen", "approach", "grasp", "lift"}


class RobotTaskStatus(RkgdTest):
    """A robot task in the simulator (four times faster than real time): while it runs, SPARQL
    over HTTP gives the latest status of every node of the known tree."""
    flags = ("--sim-speed", "4")

    def latest(self, graph):
        r = self.server.query(LATEST.format(graph=graph), "application/sparql-results+json")
        self.assertEqual(r.status, 200, r.text)
        prefix = "https://w3id.org/rkg/revt#pen_"
        out = {}
        for b in json.loads(r.text)["results"]["bindings"]:
            node = b["node"]["value"]
            self.assertTrue(node.startswith(prefix), node)
            self.assertNotIn(node[len(prefix):], out, "one latest status per node")
            out[node[len(prefix):]] = b["status"]["value"].rsplit("#", 1)[-1]
        return out

    def test_latest_status_of_every_node_while_running(self):
        r = self.server.request("POST", "/tasks", json.dumps(PEN),
                                {"Content-Type": "application/json"})
        self.assertEqual(r.status, 201, r.text)
        graph = json.loads(r.text)["historyGraph"]
        running_views = []
        deadline = time.time() + 60
        while time.time() < deadline:
            before = json.loads(self.server.request("GET", "/tasks/pen").text)
            view = self.latest(graph)
            after = json.loads(self.server.request("GET", "/tasks/pen").text)
            self.assertLessEqual(set(view), PEN_NODES)
            for status in view.values():
                self.assertIn(status, ("Running", "Success", "Failure"))
            if before["state"] == after["state"] == "Executing" and view:
                self.assertIn(view["grasp_pen"], ("Running", "Success"))
                if view["grasp_pen"] == "Running":
                    running_views.append(view)
            if after["state"] in ("Succeeded", "Failed", "Cancelled"):
                break
            time.sleep(0.3)
        self.assertEqual(self.state_of("pen"), "Succeeded")
        self.assertGreater(len(running_views), 2, running_views)
        # While the root ran, some action of the tree was running too, and the sequence order
        # shows: a node after the running one has not succeeded yet.
        order = ["align", "approach", "grasp", "lift"]
        for view in running_views:
            running = [n for n in order if view.get(n) == "Running"]
            self.assertEqual(len(running), 1, view)
            for later in order[order.index(running[0]) + 1:]:
                self.assertNotIn(later, view, view)
        # Over the run several nodes were seen running in turn.
        seen = {n for v in running_views for n in order if v.get(n) == "Running"}
        self.assertGreaterEqual(len(seen), 2, running_views)
        # At the end every node's latest tick is a success.
        final = self.latest(graph)
        self.assertEqual(set(final), PEN_NODES)
        self.assertEqual(set(final.values()), {"Success"}, final)

    def state_of(self, task_id):
        return json.loads(self.server.request("GET", f"/tasks/{task_id}").text)["state"]


class TasksNeedTokens(RkgdTest):
    def setUp(self):
        import os
        import tempfile
        self.tokens = tempfile.NamedTemporaryFile("w", delete=False)
        self.tokens.write("secret\n")
        self.tokens.close()
        os.chmod(self.tokens.name, 0o600)
        self.flags = ("--token-file", self.tokens.name)
        super().setUp()

    def test_submit_needs_the_token(self):
        body = task("t", 1, 10)
        r = self.server.request("POST", "/tasks", body, {"Content-Type": "application/json"})
        self.assertIn(r.status, (401, 403))
        r = self.server.request("POST", "/tasks", body, {"Content-Type": "application/json",
                                                          "Authorization": "Bearer secret"})
        self.assertEqual(r.status, 201, r.text)


if __name__ == "__main__":
    unittest.main()
