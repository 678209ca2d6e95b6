// SPDX-License-Identifier: MIT
// Task graphs as RDF: a task (context, objects, actor, place, control mode, constraint
// combination, tick rate, state) and its behaviour tree, converted to and from triples.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "executor/bt/registry.h"
#include "executor/bt/spec.h"
#include "executor/error.h"
#include "executor/task/triples.h"
#include "executor/task/vocabulary.h"

namespace rkg::executor::task {

/// An invalid task graph or task description. `node()` is the IRI (or JSON path) of the
/// offending resource, `problem()` what is wrong with it; what() is "<node>: <problem>".
class TaskGraphError : public ExecutorError {
 public:
  TaskGraphError(std::string node, std::string problem)
      : ExecutorError(node + ": " + problem),
        node_(std::move(node)),
        problem_(std::move(problem)) {}
  const std::string& node() const { return node_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string node_;
  std::string problem_;
};

/// A manipulated object: `kgs:Object`, linked to DBpedia with owl:sameAs.
struct TaskObject {
  std::string iri;
  std::string label;                ///< rdfs:label, may be empty
  std::vector<std::string> sameAs;  ///< e.g. http://dbpedia.org/resource/Apple
  bool operator==(const TaskObject&) const = default;
};

/// Everything a task graph says. IRIs are absolute; empty strings mean "not stated".
///
/// The tree is a bt::NodeSpec. Geometric constraints travel in its parameters:
///   `constraint` = p2p | p2l | l2l | par (the node's class kgs:P2PConstraintEvent, ...),
///   `targets`    = the kgs:hasTarget object IRIs, space-separated (a set, sorted),
///   `features`   = the kgs:hasFeature image points in kgs:featureIndex order, each
///                  "u v [featureOf-IRI]", separated by ';',
///   `tolerance`  = kgs:tolerance.
/// Built-in parameters have their own properties (kgs:numAttempts, ...); any other is a
/// kgs:hasParameter [kgs:parameterName; kgs:parameterValue].
struct TaskDescription {
  std::string iri;  ///< kgr:task_7; its local name is the task id
  std::string contextIri;
  std::string contextLabel;
  std::vector<TaskObject> objects;
  std::string actor;        ///< sem:hasActor of the task and of every tick event
  std::string place;        ///< sem:hasPlace
  std::string controlMode;  ///< kgs:WaypointControl | kgs:VelocityControl IRI
  std::string combination;  ///< kgs:SequentialCombination | kgs:ParallelCombination IRI
  double tickRate = 1.0;    ///< Hz
  /// The simulator scene the task runs in (the plain name of a file of the scenes folder,
  /// drivers/scenes: isSceneName; readers refuse anything else, paths included) and its
  /// jitter seed: `kb:initialFrame [a kb:CameraFrame; kb:sceneFile; kb:sceneSeed]`, as the
  /// knowledge base's experiences record it. Empty: the robot's default world.
  std::string scene;
  unsigned sceneSeed = 0;
  std::string state;  ///< kgs:hasTaskState IRI (Vocabulary::state; kgs:Queued when submitted)
  std::optional<bt::NodeSpec> tree;
  /// Node name -> the node's IRI (its abstract node event). Names without an entry get
  /// `revt:<task id>_<name>` when written.
  std::map<std::string, std::string> nodeIris;

  /// The task id: the local name of `iri`.
  std::string id() const;
  bool operator==(const TaskDescription&) const = default;
};

/// A scene name a task may give: a plain file name ([A-Za-z0-9_.-], not starting with '.').
bool isSceneName(std::string_view name);

/// Converts between TaskDescription and triples under one vocabulary. Node classes, the types
/// classes imply and the tree limits come from the registry (the built-ins when null).
class TaskGraphCodec {
 public:
  explicit TaskGraphCodec(Vocabulary vocabulary = {}, const bt::NodeRegistry* registry = nullptr)
      : vocab_(std::move(vocabulary)), registry_(registry) {}

  /// The triples of the task graph. Node IRIs not in `nodeIris` are generated.
  TripleSet toRdf(const TaskDescription& task) const;
  /// Reads the one kgs:Task of `graph` and its tree. Throws TaskGraphError naming the node and
  /// the problem (no task or several, no root, unknown node class without kgs:nodeType, a
  /// child without or with a duplicate kgs:childIndex, a node with two parents, a cycle,
  /// malformed parameters or features, a scene that is not a plain name, a tree past the
  /// registry's limits: checked while reading, so a graph of any depth is safe).
  TaskDescription fromRdf(const TripleSet& graph) const;

  /// The IRI a node of `task` is written with.
  std::string nodeIri(const TaskDescription& task, const std::string& name) const;
  /// The node-event class of a node: the class of its `constraint` parameter
  /// (kgs:P2PConstraintEvent, ...), else its registered type's (NodeType::rdfClass), else
  /// kgs:ActionNodeEvent.
  std::string nodeClass(const bt::NodeSpec& node) const;
  const Vocabulary& vocabulary() const { return vocab_; }
  /// The registry given, or the built-ins.
  const bt::NodeRegistry& registry() const;

 private:
  Vocabulary vocab_;
  const bt::NodeRegistry* registry_;
};

}  // namespace rkg::executor::task
