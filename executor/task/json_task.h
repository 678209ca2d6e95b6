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
/// {"u": .., "v": .., "of": name}. Throws TaskGraphError naming the JSON path and the problem.
TaskDescription parseJsonTask(std::string_view json, const Vocabulary& vocabulary,
                              std::string_view assignedId);

/// The id a JSON submission asks for ("" if none), without validating the rest.
std::string requestedJsonId(std::string_view json);

}  // namespace rkg::executor::task
