#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Seeded generator of robot manipulation histories in rkg's own vocabulary (ontology/kgs.ttl).

For each task i it writes what rkgd's executor writes: the task graph
<https://w3id.org/rkg/graph/task/task_i> (the kgs:Task, its kgs:Context, the behaviour tree as
node events with kgs:hasChild / kgs:childIndex / kgs:nodeType and parameters) and the history
graph <https://w3id.org/rkg/graph/history/task_i> (one tick instance per node per tick, with
kgs:hasStatus, kgs:tickIndex, sem:hasTimeStamp, sem:hasActor, sem:hasPlace, kgs:nextEvent and
kgs:hasConcurrentEvent). The world (robot, places, objects) is in the default graph.

Task i draws from its own random stream (seed, i): the first N tasks of a bigger dataset are
those of a smaller one. Literals are written in the form `rkg dump` gives back, so
`sort -u` of the output equals a dump of the loaded store. About 750 quads per task.

Usage: gen_history.py --tasks 30 --out DIR [--seed 7]   (writes DIR/history.nq, prints counts)
"""
import argparse
import datetime as dt
import json
import os
import random

KGS = "https://w3id.org/rkg/kgs#"
KGR = "https://w3id.org/rkg/kgr#"
REVT = "https://w3id.org/rkg/revt#"
GRAPH = "https://w3id.org/rkg/graph/"
SEM = "http://semanticweb.cs.vu.nl/2009/11/sem/"
RDF = "http://www.w3.org/1999/02/22-rdf-syntax-ns#"
RDFS = "http://www.w3.org/2000/01/rdf-schema#"
XSD = "http://www.w3.org/2001/XMLSchema#"

OBJECTS = ["marker_pen", "lemon", "bowl", "mug", "teabag", "apple", "drink_can", "sponge"]
PLACES = ["table", "shelf", "tray"]
# (engine type, event class, parameters): the robot actions and geometric constraints.
ACTIONS = [
    ("Approach", "ActionNodeEvent", ["offset"]),
    ("Grasp", "ActionNodeEvent", ["force"]),
    ("Release", "ActionNodeEvent", []),
    ("Retreat", "ActionNodeEvent", ["offset"]),
    ("P2P", "P2PConstraintEvent", ["tolerance"]),
    ("P2L", "P2LConstraintEvent", ["tolerance"]),
    ("L2L", "L2LConstraintEvent", ["tolerance"]),
    ("Par", "ParConstraintEvent", ["tolerance"]),
]
DECORATORS = [("Inverter", "InverterNodeEvent"), ("Retry", "RetryNodeEvent"),
              ("ForceSuccess", "ForceSuccessNodeEvent")]
CONTEXTS = ["move the {a} to the {b}", "grasp the {a}", "put the {a} next to the {b}",
            "hand over the \"{a}\"", "pick up the {a}\nand lift it"]


def iri(s):
    return f"<{s}>"


def lit(value, datatype=None, lang=None):
    text = str(value).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    if lang:
        return f'"{text}"@{lang}'
    return f'"{text}"^^<{XSD}{datatype}>' if datatype else f'"{text}"'


def integer(n):
    return lit(n, "integer")


def decimal(x):
    """A canonical xsd:decimal: at least one digit after the point, no trailing zeros."""
    s = f"{x:.4f}".rstrip("0")
    return lit(s + "0" if s.endswith(".") else s, "decimal")


def timestamp(t):
    """A UTC xsd:dateTime with milliseconds, as the executor writes them."""
    return lit(t.strftime("%Y-%m-%dT%H:%M:%S.") + f"{t.microsecond // 1000:03d}Z", "dateTime")


class Task:
    """One task: its tree, its ticks, and the quads of its two graphs."""

    def __init__(self, seed, i):
        self.rng = random.Random(f"{seed}:{i}")
        self.id = f"task_{i}"
        self.task_graph = iri(GRAPH + "task/" + self.id)
        self.history_graph = iri(GRAPH + "history/" + self.id)
        self.start = dt.datetime(2026, 1, 1, tzinfo=dt.timezone.utc) + dt.timedelta(minutes=10 * i)
        self.quads = []
        self.nodes = []  # (iri, engine type, class, children)

    def node(self, engine, cls, params=()):
        n = iri(f"{REVT}{self.id}_n{len(self.nodes)}")
        entry = {"iri": n, "index": len(self.nodes), "type": engine, "class": cls, "children": [], "params": list(params)}
        self.nodes.append(entry)
        return entry

    def tree(self):
        """A Sequence (or Fallback) root over 3..6 steps: actions, decorated actions, parallels."""
        root = self.node(self.rng.choice(["Sequence", "Sequence", "Fallback"]),
                         "SequenceNodeEvent")
        if root["type"] == "Fallback":
            root["class"] = "FallbackNodeEvent"
        for _ in range(self.rng.randint(3, 6)):
            kind = self.rng.random()
            if kind < 0.2:
                par = self.node("Parallel", "ParallelNodeEvent")
                par["children"] = [self.node(*self.rng.choice(ACTIONS[4:])) for _ in range(2)]
                root["children"].append(par)
            elif kind < 0.35:
                dec = self.node(*self.rng.choice(DECORATORS))
                dec["children"] = [self.node(*self.rng.choice(ACTIONS))]
                root["children"].append(dec)
            else:
                root["children"].append(self.node(*self.rng.choice(ACTIONS)))
        return root

    def emit(self, s, p, o, g):
        self.quads.append(f"{s} {p} {o} {g} .")

    def describe(self, root):
        g, rng = self.task_graph, self.rng
        task = iri(KGR + self.id)
        ctx = iri(KGR + self.id + "_context")
        a, b = rng.sample(OBJECTS, 2)
        self.emit(task, iri(RDF + "type"), iri(KGS + "Task"), g)
        self.emit(task, iri(KGS + "hasContext"), ctx, g)
        self.emit(task, iri(KGS + "hasRootNode"), root["iri"], g)
        self.emit(task, iri(KGS + "hasHistoryGraph"), self.history_graph, g)
        self.emit(task, iri(KGS + "tickRate"), integer(rng.choice([100, 250, 1000])), g)
        self.emit(task, iri(KGS + "hasControlMode"),
                  iri(KGS + rng.choice(["WaypointControl", "VelocityControl"])), g)
        self.emit(ctx, iri(RDF + "type"), iri(KGS + "Context"), g)
        self.emit(ctx, iri(RDFS + "label"), lit(rng.choice(CONTEXTS).format(a=a, b=b), lang="en"), g)
        for obj in (a, b):
            self.emit(ctx, iri(KGS + "mentionsObject"), iri(KGR + obj), g)
            self.emit(task, iri(KGS + "usesObject"), iri(KGR + obj), g)
        for n in self.nodes:
            self.emit(n["iri"], iri(RDF + "type"), iri(KGS + n["class"]), g)
            self.emit(n["iri"], iri(KGS + "nodeType"), lit(n["type"]), g)
            self.emit(n["iri"], iri(RDFS + "label"), lit(f"{n['type']} (node {n['index']})"), g)
            for k, c in enumerate(n["children"]):
                self.emit(n["iri"], iri(KGS + "hasChild"), c["iri"], g)
                self.emit(c["iri"], iri(KGS + "childIndex"), integer(k), g)
            for k, name in enumerate(n["params"]):
                p = iri(f"{n['iri'][1:-1]}_p{k}")
                self.emit(n["iri"], iri(KGS + "hasParameter"), p, g)
                self.emit(p, iri(RDF + "type"), iri(KGS + "Parameter"), g)
                self.emit(p, iri(KGS + "parameterName"), lit(name), g)
                self.emit(p, iri(KGS + "parameterValue"), decimal(rng.uniform(0.5, 20)), g)
            if n["type"] == "Retry":
                self.emit(n["iri"], iri(KGS + "numAttempts"), integer(rng.randint(2, 4)), g)
            if n["type"] in ("P2P", "P2L", "L2L", "Par"):
                target = iri(KGR + rng.choice((a, b)))
                self.emit(n["iri"], iri(KGS + "hasTarget"), target, g)
                for f in range(2):
                    pt = iri(f"{n['iri'][1:-1]}_f{f}")
                    self.emit(n["iri"], iri(KGS + "hasFeature"), pt, g)
                    self.emit(pt, iri(RDF + "type"), iri(KGS + "ImagePoint"), g)
                    self.emit(pt, iri(KGS + "featureIndex"), integer(f), g)
                    self.emit(pt, iri(KGS + "u"), decimal(rng.uniform(0, 640)), g)
                    self.emit(pt, iri(KGS + "v"), decimal(rng.uniform(0, 480)), g)
                    self.emit(pt, iri(KGS + "featureOf"), target, g)

    def run(self, root):
        """Ticks the tree: each step stays Running for a few ticks, then succeeds (or fails)."""
        rng, g = self.rng, self.history_graph
        steps = [(c, rng.randint(4, 20), rng.random() < 0.85) for c in root["children"]]
        tick, step, outcome = 0, 0, None
        place = iri(KGR + rng.choice(PLACES))
        while outcome is None:
            when = self.start + dt.timedelta(milliseconds=10 * tick + rng.randint(0, 9))
            child, left, ok = steps[step]
            done = left == 1
            status = ("Success" if ok else "Failure") if done else "Running"
            events = self.tick_subtree(child, tick, when, status, place)
            heads = [events[0]]  # the root's children ticked this tick
            if done:
                last = step == len(steps) - 1
                if root["type"] == "Sequence":
                    outcome = "Failure" if not ok else ("Success" if last else None)
                else:
                    outcome = "Success" if ok else ("Failure" if last else None)
                if outcome is None and step + 1 < len(steps):
                    nxt, _, _ = steps[step + 1]
                    following = self.tick_subtree(nxt, tick, when, "Running", place)
                    self.emit(events[0], iri(KGS + "nextEvent"), following[0], g)
                    heads.append(following[0])
                    step += 1
            else:
                steps[step] = (child, left - 1, ok)
            root_event = self.instance(root, tick, when, outcome or "Running", place)
            for h in heads:
                self.emit(root_event, iri(SEM + "hasSubEvent"), h, g)
            tick += 1
        task = iri(KGR + self.id)
        self.state = "Succeeded" if outcome == "Success" else "Failed"
        self.emit(task, iri(KGS + "hasTaskState"), iri(KGS + self.state), self.task_graph)
        self.emit(task, iri(SEM + "hasBeginTimeStamp"), timestamp(self.start), self.task_graph)
        self.emit(task, iri(SEM + "hasEndTimeStamp"),
                  timestamp(self.start + dt.timedelta(milliseconds=10 * tick)), self.task_graph)
        return tick

    def instance(self, n, tick, when, status, place):
        g = self.history_graph
        e = iri(f"{n['iri'][1:-1]}_t{tick}")
        self.emit(n["iri"], iri(SEM + "hasSubEvent"), e, g)
        self.emit(e, iri(RDF + "type"), iri(KGS + n["class"]), g)
        self.emit(e, iri(KGS + "hasStatus"), iri(REVT + status), g)
        self.emit(e, iri(KGS + "tickIndex"), integer(tick), g)
        self.emit(e, iri(SEM + "hasTimeStamp"), timestamp(when), g)
        self.emit(e, iri(SEM + "hasActor"), iri(KGR + "gen3"), g)
        self.emit(e, iri(SEM + "hasPlace"), place, g)
        return e

    def tick_subtree(self, n, tick, when, status, place):
        """The tick instances of n and its children this tick; the first one is n's."""
        e = self.instance(n, tick, when, status, place)
        out = [e]
        for c in n["children"]:
            child_status = status
            if n["type"] == "Inverter" and status != "Running":
                child_status = "Failure" if status == "Success" else "Success"
            sub = self.tick_subtree(c, tick, when, child_status, place)
            rel = "hasConcurrentEvent" if n["type"] == "Parallel" else None
            if rel:
                self.emit(e, iri(KGS + rel), sub[0], self.history_graph)
            else:
                self.emit(e, iri(SEM + "hasSubEvent"), sub[0], self.history_graph)
            out += sub
        return out


def world():
    """The default graph: the robot, the places and the objects."""
    out = [f"{iri(KGR + 'gen3')} {iri(RDF + 'type')} {iri(SEM + 'Actor')} .",
           f"{iri(KGR + 'gen3')} {iri(RDFS + 'label')} {lit('Kinova Gen3 (simulated, 7 DoF)', lang='en')} .",
           f"{iri(KGR + 'gen3')} {iri(RDFS + 'comment')} {lit('arm à 7 axes')} ."]
    for p in PLACES:
        out.append(f"{iri(KGR + p)} {iri(RDF + 'type')} {iri(SEM + 'Place')} .")
        out.append(f"{iri(KGR + p)} {iri(RDFS + 'label')} {lit(p.replace('_', ' '), lang='en')} .")
    for o in OBJECTS:
        out.append(f"{iri(KGR + o)} {iri(RDF + 'type')} {iri(KGS + 'Object')} .")
        out.append(f"{iri(KGR + o)} {iri(RDFS + 'label')} {lit(o.replace('_', ' '), lang='en')} .")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tasks", type=int, required=True)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--out", required=True, help="output directory (history.nq goes there)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    counts = {"tasks": args.tasks, "seed": args.seed, "quads": 0, "ticks": 0, "succeeded": 0}
    with open(os.path.join(args.out, "history.nq"), "w", encoding="utf-8") as f:
        lines = world()
        f.write("\n".join(lines) + "\n")
        counts["quads"] += len(lines)
        for i in range(args.tasks):
            t = Task(args.seed, i)
            root = t.tree()
            t.describe(root)
            counts["ticks"] += t.run(root)
            counts["succeeded"] += t.state == "Succeeded"
            f.write("\n".join(t.quads) + "\n")
            counts["quads"] += len(t.quads)
    print(json.dumps(counts))


if __name__ == "__main__":
    main()
