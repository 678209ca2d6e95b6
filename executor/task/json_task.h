// SPDX-License-Identifier: MIT
// Task submissions in JSON (context, objects, optional explicit tree) to TaskDescription.
#pragma once

#include <string>
#include <string_view>

#include "executor/task/task_graph.h"

namespace rkg::executor::task {

/// Parses a JSON task submission:
/// ```json
/// { "id": "task_7",                       // optional; the service assigns one otherwise
///   "context": "apple to bowl",           // or {"iri": "...", "label": "..."}
///   "objects": [ {"name": "Apple_2", "dbpedia": "Apple", "label": "apple"} ],
///   "actor": "robot_1", "place": "kitchen_table",
///   "controlMode": "velocity" | "waypoint", "combination": "parallel" | "sequential",
///   "tickRate": 1.0,
///   "scene": "marker_pen.json", "seed": 3, // the simulator world (drivers/scenes), optional
///   "tree": { "type": "Sequence", "name": "root", "params": {"k": 1},
///             "children": [ ... ] } }     // optional: else specified from the knowledge base
/// ```
/// Names are kgr: local names unless they are absolute IRIs ("http..." / "https..."); a
/// "dbpedia" value is a dbr: local name or an IRI. Tree parameter values may be strings,
/// numbers or booleans; "targets" may be an array of object names, "features" an array of
/// {"u": .., "v": .., "of": name}. A node's "name" is optional: an unnamed node is named
/// "<type>_<pre-order index>" (as NodeRegistry names nodes), so that every node has an IRI.
/// With a registry (else the built-ins): a declared Integer, Number or Boolean parameter
/// must be a JSON number or boolean of that kind, and the tree must keep the registry's
/// limits, checked while parsing (so no input is parsed, built or stored past them). A "scene"
/// is a plain file name (isSceneName). Throws TaskGraphError naming the JSON path and the
/// problem (for a limit: its name and value).
TaskDescription parseJsonTask(std::string_view json, const Vocabulary& vocabulary,
                              std::string_view assignedId,
                              const bt::NodeRegistry* registry = nullptr);

/// The id a JSON submission asks for ("" if none), without validating the rest.
std::string requestedJsonId(std::string_view json);

}  // namespace rkg::executor::task
