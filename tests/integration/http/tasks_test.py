# SPDX-License-Identifier: MIT
"""REST tasks against a real rkgd: submit, watch the history grow over SPARQL while the task
runs, status, events (SSE), cancel, and errors (400 for a bad tree, 404, tokens)."""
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
