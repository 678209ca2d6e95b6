// SPDX-License-Identifier: MIT
// A scenario script as a behaviour tree, and its run through the executor into the store.
#include "executor/robot/scenario_task.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <sstream>

#include <nlohmann/json.hpp>

#include "executor/conceptualizer.h"
#include "executor/executor.h"
#include "executor/robot/robot_actions.h"

namespace rkg::executor::robot {

namespace {

using control::TaskNode;

std::string number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string axesText(const std::vector<control::MotorAxis>& axes) {
  static const char* const kNames[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  std::string s;
  for (control::MotorAxis a : axes) s += (s.empty() ? "" : " ") + std::string(kNames[int(a)]);
  return s;
}

bt::NodeSpec servoNode(const control::ConstraintSpec& c,
                       const std::vector<control::MotorAxis>& axes) {
  bt::NodeSpec n;
  n.type = "Servo";
  n.params.set("constraint", control::constraintName(c.type));
  n.params.set("points", formatPoints(c));
  if (c.tolerance > 0) n.params.set("tolerance", number(c.tolerance));
  if (c.weight != control::ConstraintSpec::make(c.type, c.first, c.second).weight)
    n.params.set("weight", number(c.weight));
  if (!axes.empty()) n.params.set("axes", axesText(axes));
  return n;
}

bt::NodeSpec convert(const TaskNode& t, int& counter) {
  const int id = counter++;
  bt::NodeSpec n;
  std::string kind;
  switch (t.kind) {
    case TaskNode::Kind::Sequence:
      n.type = "Sequence";
      kind = "sequence";
      for (const TaskNode& c : t.children) n.children.push_back(convert(c, counter));
      break;
    case TaskNode::Kind::Parallel:
      n.type = "Parallel";
      kind = "parallel";
      for (const TaskNode& c : t.children) {
        bt::NodeSpec s = servoNode(c.constraint, c.axes.empty() ? t.axes : c.axes);
        s.name = "n" + std::to_string(counter++) + "_servo_" +
                 control::constraintName(c.constraint.type);
        n.children.push_back(std::move(s));
      }
      break;
    case TaskNode::Kind::Constraint:
      n = servoNode(t.constraint, t.axes);
      kind = std::string("servo_") + control::constraintName(t.constraint.type);
      break;
    case TaskNode::Kind::Approach:
      n.type = "Approach";
      kind = "approach";
      n.params.set("object", t.approach.object);
      n.params.set("path",
                   t.approach.path == control::ApproachOptions::Path::Down ? "down" : "grasp");
      n.params.set("reach", number(t.approach.reach));
      n.params.set("clearance", number(t.approach.clearance));
      n.params.set("speed", number(t.approach.speed));
      break;
    case TaskNode::Kind::Grasp:
      n.type = "Grasp";
      kind = "grasp";
      break;
    case TaskNode::Kind::Release:
      n.type = "Release";
      kind = "release";
      break;
    case TaskNode::Kind::Retreat:
      n.type = "Retreat";
      kind = "retreat";
      n.params.set("distance", number(t.distance));
      if (t.direction != std::array<double, 3>{0, 0, -1} ||
          t.frame != drivers::ReferenceFrame::Tool) {
        n.params.set("direction", number(t.direction[0]) + " " + number(t.direction[1]) + " " +
                                      number(t.direction[2]));
        n.params.set("frame", t.frame == drivers::ReferenceFrame::Base ? "base" : "tool");
      }
      break;
  }
  n.name = "n" + std::to_string(id) + "_" + kind;
  return n;
}

std::uint64_t countQuads(const storage::Snapshot& snap, const std::string& s, const std::string& p,
                         const std::string& o, const std::string& g) {
  storage::QuadPattern q;
  auto id = [&](const std::string& iri, std::optional<storage::TermId>& slot) {
    if (iri.empty()) return true;
    slot = snap.lookup(storage::Term::iri(iri));
    return slot.has_value();
  };
  std::optional<storage::TermId> sid, pid, oid, gid;
  if (!id(s, sid) || !id(p, pid) || !id(o, oid) || !id(g, gid)) return 0;
  if (sid) q.s = *sid;
  if (pid) q.p = *pid;
  if (oid) q.o = *oid;
  if (gid) q.g = *gid;
  return snap.count(q);
}

}  // namespace

bt::NodeSpec scenarioTree(const control::TaskNode& script) {
  int counter = 0;
  return convert(script, counter);
}

task::TaskDescription scenarioTask(const control::Scenario& scenario, const std::string& id,
                                   const task::Vocabulary& v,
                                   std::optional<control::ControlMode> mode, unsigned seed) {
  task::TaskDescription t;
  t.iri = v.taskIri(id);
  t.contextIri = v.kgr("ctx_" + id);
  t.contextLabel = scenario.name;
  for (const std::string& name : scenario.objectNames)
    t.objects.push_back({v.kgr(id + "_" + name), name, {}});
  t.actor = v.kgr("gen3");
  t.place = v.kgr("workbench");
  const control::ControlMode m = mode.value_or(scenario.controller.mode);
  t.controlMode =
      v.kgs(m == control::ControlMode::Waypoint ? "WaypointControl" : "VelocityControl");
  bool parallel = false;
  auto walk = [&](auto& self, const TaskNode& n) -> void {
    parallel = parallel || n.kind == TaskNode::Kind::Parallel;
    for (const TaskNode& c : n.children) self(self, c);
  };
  walk(walk, scenario.task);
  t.combination = v.kgs(parallel ? "ParallelCombination" : "SequentialCombination");
  t.scene = scenario.scene;
  t.sceneSeed = seed;
  t.tree = scenarioTree(scenario.task);
  return t;
}

SimulateResult simulateScenario(const control::Scenario& scenario, storage::QuadStore& store,
                                const SimulateOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  SessionOptions so;
  so.scenesDir = options.scenesDir;
  so.controller = scenario.controller;
  if (options.mode) so.controller.mode = *options.mode;
  so.objects = scenario.objects;
  so.recordDir = options.recordDir;
  so.driver = options.driver.empty() ? drivers::defaultDriver() : options.driver;
  RobotSession session(so);

  bt::NodeRegistry registry = bt::NodeRegistry::withBuiltins();
  registerRobotActions(registry, session);
  bt::VirtualClock clock;
  executor::ExecutorOptions eo;
  eo.virtualClock = &clock;
  eo.maxTicksPerTask = options.maxTicks;
  executor::StoreEventWriter writer(store);
  executor::Executor executor(store, std::move(registry), writer, eo);
  executor.setEnvironment(&session);

  const task::Vocabulary& v = executor.vocabulary();
  std::string id = options.taskId;
  if (id.empty()) {
    std::string name;
    for (char c : scenario.name) name += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    id = "sim_" + name + "_" +
         std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                            std::chrono::system_clock::now().time_since_epoch())
                            .count());
  }
  task::TaskDescription task = scenarioTask(scenario, id, v, options.mode, options.seed);
  task.tickRate = options.tickRate;
  task.state = v.state(task::TaskState::Queued);
  task::TaskGraphCodec codec(v, &executor.registry());
  {
    // Validate against the registry before anything is stored.
    (void)executor.registry().build(*task.tree);
    const task::TripleSet triples = codec.toRdf(task);
    auto txn = store.write();
    const storage::TermId g = txn.intern(storage::Term::iri(v.taskGraph(id)));
    if (txn.graphExists(g)) throw std::runtime_error("task " + id + " exists already");
    txn.createGraph(g);
    for (const task::Triple& t : triples.triples())
      txn.insert({txn.intern(t.s), txn.intern(t.p), txn.intern(t.o), g});
    txn.commit();
  }
  std::optional<task::TaskState> state;
  std::string message;
  std::uint64_t ticks = 0;
  executor.setListener([&](const executor::TaskEvent& e) {
    if (e.taskId != id) return;
    if (e.kind == executor::TaskEvent::Kind::Tick) ticks = e.tick + 1;
    if (e.kind == executor::TaskEvent::Kind::State) {
      state = e.state;
      message = e.message;
    }
  });
  while (executor.runNext() && !(state && task::isFinal(*state))) {
  }

  SimulateResult r;
  r.simulator = so.driver;
  r.state = state ? std::string(task::toString(*state)) : "";
  r.reason = message;
  r.taskId = id;
  r.ticks = ticks;
  r.taskIri = task.iri;
  r.historyGraph = v.historyGraph(id);
  r.virtualSeconds = session.now();
  r.simSteps = session.simSteps();
  r.held = session.heldObject();
  r.steps = session.records();
  bool ok = state == task::TaskState::Succeeded;
  const control::Expectation& ex = scenario.expect;
  if (!ex.held.empty() && r.held != ex.held) {
    if (ok) r.reason = "expected to hold " + ex.held;
    ok = false;
  }
  std::vector<std::pair<std::string, std::string>> inside = ex.moreInside;
  if (!ex.insideObject.empty() &&
      std::find(inside.begin(), inside.end(), std::pair{ex.insideObject, ex.insideContainer}) ==
          inside.end())
    inside.insert(inside.begin(), {ex.insideObject, ex.insideContainer});
  for (const auto& [object, container] : inside)
    if (!session.isInside(object, container)) {
      if (ok) r.reason = object + " is not inside " + container;
      ok = false;
    }
  r.success = ok;
  const storage::Snapshot snap = store.read();
  r.historyQuads = countQuads(snap, "", "", "", r.historyGraph);
  if (countQuads(snap, "", "", "", v.knowledgeGraph(id)) > 0)
    r.knowledgeGraph = v.knowledgeGraph(id);
  const std::string type = task::Vocabulary::rdf("type");
  for (const char* c :
       {"P2PConstraintEvent", "P2LConstraintEvent", "L2LConstraintEvent", "ParConstraintEvent"})
    r.constraintEvents += countQuads(snap, "", type, v.kgs(c), r.historyGraph);
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

std::string SimulateResult::toJson() const {
  nlohmann::json j;
  j["success"] = success;
  j["simulator"] = simulator;
  j["state"] = state;
  j["reason"] = reason;
  j["task"] = taskIri;
  j["task_id"] = taskId;
  j["history_graph"] = historyGraph;
  if (!knowledgeGraph.empty()) j["knowledge_graph"] = knowledgeGraph;
  j["virtual_seconds"] = virtualSeconds;
  j["ticks"] = ticks;
  j["sim_steps"] = simSteps;
  j["wall_seconds"] = wallSeconds;
  j["held"] = held;
  j["history_quads"] = historyQuads;
  j["constraint_events"] = constraintEvents;
  nlohmann::json steps = nlohmann::json::array();
  for (const ActionRecord& s : this->steps)
    steps.push_back({{"node", s.node},
                     {"name", s.description},
                     {"status", control::stepStatusName(s.status)},
                     {"reason", s.reason},
                     {"begin", s.begin},
                     {"seconds", s.seconds},
                     {"final_error", s.finalError}});
  j["steps"] = steps;
  return j.dump();
}

}  // namespace rkg::executor::robot
