#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
# Writes experiences.trig and evaluation.trig: annotated move-and-grasp demonstrations.
"""Regenerate with `python3 ontology/kb/generate_kb.py` (writes next to this script).

Each demonstration is one named graph shaped like the executor's abstracted experience:
the kgs:Task (context, objects with owl:sameAs DBpedia links, control mode, constraint
combination, task state kgs:Succeeded), its behaviour tree (constraint nodes typed
kgs:P2PConstraintEvent ... with kgs:hasTarget), the root's outcome revt:Success, the action
(sem:eventType) and the initial camera frame (a simulator scene file, seed and camera pose).
"""
import os

KGS = "https://w3id.org/rkg/kgs#"
GRAPHS = "https://w3id.org/rkg/graph/"

DBR = {
    "apple": "Apple", "basket": "Basket", "candy": "Candy", "marker pen": "Marker_pen",
    "box": "Box", "drink can": "Drink_can", "mug": "Mug", "teabag": "Tea_bag",
    "tennis ball": "Tennis_ball", "lemon": "Lemon", "bowl": "Bowl",
}
# Scene object names (drivers/scenes) of each concept, for the point references.
SCENE_NAME = {"marker pen": "pen", "drink can": "can", "tennis ball": "tennis_ball"}

# How each object is grasped: (combination, constraints before the approach).
GRASP = {
    "apple": ("seq", [("p2p", "gripper.grasp_point", "{o}.centroid")]),
    "lemon": ("seq", [("p2p", "gripper.grasp_point", "{o}.centroid")]),
    "teabag": ("seq", [("p2p", "gripper.grasp_point", "{o}.centroid")]),
    "tennis ball": ("seq", [("p2p", "gripper.grasp_point", "{o}.centroid")]),
    "candy": ("seq", [("p2l", "{o}.centroid", "gripper.finger_line"),
                      ("p2p", "gripper.grasp_point", "{o}.centroid")]),
    "drink can": ("seq", [("p2l", "{o}.centroid", "gripper.finger_line"),
                          ("p2p", "gripper.grasp_point", "{o}.centroid")]),
    "mug": ("seq", [("p2l", "{o}.centroid", "gripper.finger_line"),
                    ("p2p", "gripper.grasp_point", "{o}.centroid")]),
    "marker pen": ("par", [("par", "gripper.slot", "{o}.axis"),
                           ("p2p", "gripper.grasp_point", "{o}.centroid")]),
}

CATEGORY = {"food": "MoveAndGrasp_Food", "pen": "MoveAndGrasp_MarkerPen",
            "utility": "MoveAndGrasp_Utility"}

# (id, context, action, objects, scene, seed, category)
KB = [
    ("exp_01", "grasp the apple", "grasp", ["apple"], "apple_basket", 1, "food"),
    ("exp_02", "grasp the apple", "grasp", ["apple"], "apple_basket", 2, "food"),
    ("exp_03", "pick up the apple", "grasp", ["apple"], "composition_fruits", 3, "food"),
    ("exp_04", "move the apple to the basket", "move", ["apple", "basket"], "apple_basket", 4, "food"),
    ("exp_05", "move the apple to the basket", "move", ["apple", "basket"], "composition_fruits", 5, "food"),
    ("exp_06", "grasp the candy", "grasp", ["candy"], "composition_fruits", 6, "food"),
    ("exp_07", "grasp the candy", "grasp", ["candy"], "composition_fruits", 7, "food"),
    ("exp_08", "grasp the marker pen", "grasp", ["marker pen"], "marker_pen", 8, "pen"),
    ("exp_09", "grasp the marker pen", "grasp", ["marker pen"], "marker_pen", 9, "pen"),
    ("exp_10", "grasp the marker pen", "grasp", ["marker pen"], "pen_box", 10, "pen"),
    ("exp_11", "move the marker pen to the box", "move", ["marker pen", "box"], "pen_box", 11, "pen"),
    ("exp_12", "move the marker pen to the box", "move", ["marker pen", "box"], "pen_box", 12, "pen"),
    ("exp_13", "grasp the drink can", "grasp", ["drink can"], "drink_can", 13, "utility"),
    ("exp_14", "grasp the drink can", "grasp", ["drink can"], "drink_can", 14, "utility"),
    ("exp_15", "grasp the mug", "grasp", ["mug"], "teabag_mug", 15, "utility"),
    ("exp_16", "move the teabag to the mug", "move", ["teabag", "mug"], "teabag_mug", 16, "utility"),
    ("exp_17", "grasp the teabag", "grasp", ["teabag"], "teabag_mug", 17, "utility"),
    ("exp_18", "grasp the tennis ball", "grasp", ["tennis ball"], "drawer_ball", 18, "utility"),
    ("exp_19", "move the tennis ball to the box", "move", ["tennis ball", "box"], "drawer_ball", 19, "utility"),
]

EVAL = [
    ("ev_01", "grasp the apple", "grasp", ["apple"], "apple_basket", 101, "food"),
    ("ev_02", "grasp the apple", "grasp", ["apple"], "composition_fruits", 102, "food"),
    ("ev_03", "move the apple to the basket", "move", ["apple", "basket"], "apple_basket", 103, "food"),
    ("ev_04", "grasp the candy", "grasp", ["candy"], "composition_fruits", 104, "food"),
    ("ev_05", "pick up the candy", "grasp", ["candy"], "composition_fruits", 105, "food"),
    ("ev_06", "move the apple to the basket", "move", ["apple", "basket"], "composition_fruits", 106, "food"),
    ("ev_07", "grasp the apple", "grasp", ["apple"], "apple_basket", 107, "food"),
    ("ev_08", "grasp the lemon", "grasp", ["lemon"], "lemon_bowl", 108, "food"),
    ("ev_09", "move the lemon to the bowl", "move", ["lemon", "bowl"], "lemon_bowl", 109, "food"),
    ("ev_10", "grasp the marker pen", "grasp", ["marker pen"], "pen_box", 110, "pen"),
    ("ev_11", "grasp the drink can", "grasp", ["drink can"], "drink_can", 111, "utility"),
    ("ev_12", "move the teabag to the mug", "move", ["teabag", "mug"], "teabag_mug", 112, "utility"),
]

HEADER = """# SPDX-License-Identifier: MIT
# {what} Generated by generate_kb.py; edit that script, not this file.
@prefix kgs:  <https://w3id.org/rkg/kgs#> .
@prefix kgr:  <https://w3id.org/rkg/kgr#> .
@prefix revt: <https://w3id.org/rkg/revt#> .
@prefix kb:   <https://w3id.org/rkg/kb#> .
@prefix sem:  <http://semanticweb.cs.vu.nl/2009/11/sem/> .
@prefix dbr:  <http://dbpedia.org/resource/> .
@prefix dct:  <http://purl.org/dc/terms/> .
@prefix rdf:  <http://www.w3.org/1999/02/22-rdf-syntax-ns#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
@prefix owl:  <http://www.w3.org/2002/07/owl#> .
@prefix xsd:  <http://www.w3.org/2001/XMLSchema#> .

"""

CLASS = {"p2p": "P2PConstraintEvent", "p2l": "P2LConstraintEvent",
         "l2l": "L2LConstraintEvent", "par": "ParConstraintEvent"}


def slug(concept):
    return concept.replace(" ", "_")


def tree(tid, action, objects):
    """Returns the list of (name, type, class, params, children) nodes, the root first."""
    main = objects[0]
    comb, grasp = GRASP[main]
    so = SCENE_NAME.get(main, slug(main))
    nodes = []  # (name, type, cls, params dict, targets)
    children = []
    k = 0

    def servo(kind, a, b, target, obj_scene):
        nonlocal k
        k += 1
        name = f"c{k}_{kind}"
        pts = f"{a.format(o=obj_scene)} {b.format(o=obj_scene)}"
        nodes.append((name, "Servo", "kgs:" + CLASS[kind], {"points": pts}, [target]))
        return name

    obj_iri = {o: f"kgr:{tid}_{slug(o)}" for o in objects}
    grasp_names = [servo(kind, a, b, obj_iri[main], so) for kind, a, b in grasp]
    if comb == "par":
        nodes.append(("align", "Parallel", "kgs:ParallelNodeEvent", {"successThreshold": str(len(grasp_names))}, []))
        children.append(("align", grasp_names))
        top = ["align"]
    else:
        top = list(grasp_names)
    for step in ("approach", "grasp", "retreat"):
        nodes.append((step, step.capitalize(), "kgs:ActionNodeEvent", {"object": so} if step == "approach" else {}, []))
        top.append(step)
    if action == "move":
        dest = objects[1]
        ds = SCENE_NAME.get(dest, slug(dest))
        top.append(servo("p2p", "gripper.grasp_point", "{o}.center", obj_iri[dest], ds))
        for step in ("place", "release", "withdraw"):
            typ = {"place": "Approach", "release": "Release", "withdraw": "Retreat"}[step]
            nodes.append((step, typ, "kgs:ActionNodeEvent", {"object": ds} if step == "place" else {}, []))
            top.append(step)
    nodes.insert(0, ("root", "Sequence", "kgs:SequenceNodeEvent", {}, []))
    children.insert(0, ("root", top))
    return comb, nodes, children, obj_iri


def graph(row, evaluation):
    tid, context, action, objects, scene, seed, cat = row
    comb, nodes, children, obj_iri = tree(tid, action, objects)
    out = []
    g = f"<{GRAPHS}{'eval' if evaluation else 'kb'}/{tid}>"
    out.append(f"{g} {{")
    t = f"kgr:{tid}"
    ctx = f"kgr:{tid}_context"
    out.append(f"  {t} a kgs:Task ;")
    out.append(f"    kgs:hasContext {ctx} ;")
    for o in objects:
        out.append(f"    kgs:usesObject {obj_iri[o]} ;")
    out.append(f"    sem:hasActor kgr:gen3 ;\n    sem:hasPlace kgr:workbench ;")
    out.append("    kgs:hasControlMode kgs:VelocityControl ;")
    out.append(f"    kgs:hasCombination kgs:{'ParallelCombination' if comb == 'par' else 'SequentialCombination'} ;")
    out.append('    kgs:tickRate "1"^^xsd:double ;')
    out.append("    kgs:hasTaskState kgs:Succeeded ;")
    out.append(f"    sem:eventType kb:{action.capitalize()} ;")
    out.append(f"    kb:taskCategory kb:{CATEGORY[cat]} ;")
    out.append(f"    kb:initialFrame kgr:{tid}_frame0 ;")
    out.append(f"    kgs:hasRootNode revt:{tid}_root .")
    out.append(f'  {ctx} a kgs:Context ; rdfs:label "{context}" ;')
    out.append("    " + " ; ".join(f"kgs:mentionsObject {obj_iri[o]}" for o in objects) + " .")
    for o in objects:
        out.append(f'  {obj_iri[o]} a kgs:Object ; rdfs:label "{o}" ; owl:sameAs dbr:{DBR[o]} .')
    out.append("  kgr:gen3 a sem:Actor .\n  kgr:workbench a sem:Place .")
    out.append(f'  kgr:{tid}_frame0 a kb:CameraFrame ; kb:sceneFile "{scene}.json" ; '
               f'kb:sceneSeed {seed} ;\n    kb:cameraPosition "0.42 0.0 0.30" ; kb:cameraRpyDeg "180 0 -90" .')
    child_map = dict(children)
    index = {}
    for parent, kids in children:
        for i, kid in enumerate(kids):
            index[kid] = (parent, i)
    for name, typ, cls, params, targets in nodes:
        n = f"revt:{tid}_{name}"
        parts = [f"a {cls}", f'kgs:nodeType "{typ}"']
        if name == "root":
            parts.append("kgs:hasStatus revt:Success")
        for kid in child_map.get(name, []):
            parts.append(f"kgs:hasChild revt:{tid}_{kid}")
        if name in index:
            parts.append(f'kgs:childIndex "{index[name][1]}"^^xsd:integer')
        for tg in targets:
            parts.append(f"kgs:hasTarget {tg}")
        for pname, val in params.items():
            if pname == "successThreshold":
                parts.append(f'kgs:successThreshold "{val}"^^xsd:integer')
            else:
                p = f"{n}_p_{pname}"
                parts.append(f"kgs:hasParameter {p}")
        out.append(f"  {n} " + " ;\n    ".join(parts) + " .")
        for pname, val in params.items():
            if pname != "successThreshold":
                p = f"{n}_p_{pname}"
                out.append(f'  {p} a kgs:Parameter ; kgs:parameterName "{pname}" ; kgs:parameterValue "{val}" .')
    out.append("}\n")
    return "\n".join(out)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "experiences.trig"), "w") as f:
        f.write(HEADER.format(what="The knowledge base: 19 annotated, successful move-and-grasp experiences."))
        for row in KB:
            f.write(graph(row, False) + "\n")
    with open(os.path.join(here, "evaluation.trig"), "w") as f:
        f.write(HEADER.format(what="The evaluation set: 12 further demonstrations; their trees are the ground truth."))
        for row in EVAL:
            f.write(graph(row, True) + "\n")


if __name__ == "__main__":
    main()
