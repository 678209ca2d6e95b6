# SPDX-License-Identifier: MIT
"""Robot tasks against a real rkgd with the simulated Gen3: every file of ontology/tasks is
submitted as it is and must end Succeeded; context-only tasks taken from the evaluation set
(ontology/kb/evaluation.trig) are specified from the knowledge base at submission, run in the
simulator and their experience lands in the knowledge base; an unspecifiable context is a 400
that stores nothing."""
import glob
import json
import os
import re
import time
import unittest

from rkgd_harness import RkgdTest

ROOT = os.environ.get("RKG_SOURCE_DIR",
                      os.path.join(os.path.dirname(__file__), "..", "..", ".."))
KGS = "https://w3id.org/rkg/kgs#"
KB = "https://w3id.org/rkg/kb#"


def evaluation_contexts():
    with open(os.path.join(ROOT, "ontology", "kb", "evaluation.trig")) as f:
        return re.findall(r'_context a kgs:Context ; rdfs:label "([^"]+)"', f.read())


class RobotTasks(RkgdTest):
    flags = ("--sim-speed", "0")

    def submit(self, body):
        return self.server.request("POST", "/tasks", body, {"Content-Type": "application/json"})

    def wait(self, task_id, timeout=120):
        deadline = time.time() + timeout
        while time.time() < deadline:
            s = json.loads(self.server.request("GET", f"/tasks/{task_id}").text)
            if s["state"] in ("Succeeded", "Failed", "Cancelled"):
                return s
            time.sleep(0.2)
        self.fail(f"{task_id} did not finish")

    def ask(self, sparql):
        r = self.server.query(sparql, "application/sparql-results+json")
        self.assertEqual(r.status, 200, r.text)
        return json.loads(r.text)["boolean"]

    def test_every_example_task_succeeds(self):
        files = sorted(glob.glob(os.path.join(ROOT, "ontology", "tasks", "*.json")))
        self.assertGreaterEqual(len(files), 3)
        submitted = []
        for path in files:
            with open(path, "rb") as f:
                body = f.read()
            r = self.submit(body)
            self.assertEqual(r.status, 201, f"{path}: {r.text}")
            reply = json.loads(r.text)
            context_only = "tree" not in json.loads(body)
            if context_only:
                self.assertIn("specification", reply, path)
                self.assertTrue(reply["specification"]["experience"], path)
            submitted.append((path, reply["id"], context_only))
        for path, task_id, context_only in submitted:
            s = self.wait(task_id)
            self.assertEqual(s["state"], "Succeeded", f"{os.path.basename(path)}: {s}")
            self.assertIn("knowledgeGraph", s)
            self.assertTrue(self.ask(
                f"ASK {{ GRAPH <{s['knowledgeGraph']}> {{ <{s['iri']}> <{KGS}hasTaskState> "
                f"<{KGS}Succeeded> ; <{KGS}hasRootNode> ?r }} }}"), path)

    def test_evaluation_contexts_are_specified_and_run(self):
        contexts = evaluation_contexts()
        chosen = [c for c in ("grasp the lemon", "move the lemon to the bowl") if c in contexts]
        self.assertEqual(len(chosen), 2, contexts)
        for context in chosen:
            r = self.submit(json.dumps({"context": context}))
            self.assertEqual(r.status, 201, r.text)
            reply = json.loads(r.text)
            spec = reply["specification"]
            # "lemon" (and "bowl") are in no experience: canonicalization found the nearest.
            self.assertTrue(spec["found"], spec)
            self.assertEqual(spec["decidedBy"], "canonical", spec)
            s = self.wait(reply["id"])
            self.assertEqual(s["state"], "Succeeded", f"{context}: {s}")
            kb = s["knowledgeGraph"]
            # The experience is in the knowledge base: its context, its constraints, its world.
            self.assertTrue(self.ask(
                f'ASK {{ GRAPH <{kb}> {{ <{s["iri"]}> <{KGS}hasContext> ?c . '
                f'?c <http://www.w3.org/2000/01/rdf-schema#label> "{context}" . '
                f'?n a <{KGS}P2PConstraintEvent> ; <http://semanticweb.cs.vu.nl/2009/11/sem/hasSubEvent> ?i . '
                f'<{s["iri"]}> <{KB}initialFrame>/<{KB}sceneFile> ?scene }} }}'), context)
            # The explanation was stored with the task graph.
            self.assertTrue(self.ask(
                f'ASK {{ GRAPH <{s["taskGraph"]}> {{ <{s["iri"]}> <{KB}specifiedBy> ?x . '
                f'?x <{KB}usedExperience> ?e }} }}'), context)

    def test_unspecifiable_context_is_refused_and_stores_nothing(self):
        before = json.loads(self.server.request("GET", "/tasks").text)
        r = self.submit(json.dumps({"context": "juggle the flamingo"}))
        self.assertError(r, 400)
        self.assertIn("juggle the flamingo", r.text)
        self.assertIn("$.context", r.text)
        self.assertEqual(json.loads(self.server.request("GET", "/tasks").text), before)
        # A robot node with a bad parameter is a 400 naming the node and the parameter.
        r = self.submit(json.dumps({"tree": {"type": "Servo", "name": "s",
                                             "params": {"constraint": "p3p", "points": "a.b c.d"}}}))
        self.assertError(r, 400)
        self.assertIn("p3p", r.text)


if __name__ == "__main__":
    unittest.main()
