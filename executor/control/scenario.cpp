// SPDX-License-Identifier: MIT
// Scenario parsing and the scripted run of a scenario in the simulator.
#include "executor/control/scenario.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "drivers/factory.h"
#include "executor/perception/object_description.h"

namespace rkg::executor::control {

namespace {
using nlohmann::json;

Operand parseOperand(const json& j, bool line) {
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    const auto dot = s.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == s.size())
      throw ScenarioError("feature '" + s + "' must be object.feature");
    return line ? Operand::line(s.substr(0, dot), s.substr(dot + 1))
                : Operand::point(s.substr(0, dot), s.substr(dot + 1));
  }
  if (j.is_array() && !line && j.size() == 2 && j[0].is_number())
    return Operand::fixedPoint({j[0].get<double>(), j[1].get<double>()});
  if (j.is_array() && line && j.size() == 2 && j[0].is_array())
    return Operand::fixedLine({j[0][0].get<double>(), j[0][1].get<double>()},
                              {j[1][0].get<double>(), j[1][1].get<double>()});
  throw ScenarioError("bad constraint operand " + j.dump());
}

std::vector<MotorAxis> parseAxes(const json& list) {
  std::vector<MotorAxis> axes;
  for (const json& a : list) {
    const auto axis = parseMotorAxis(a.get<std::string>());
    if (!axis) throw ScenarioError("unknown motor axis " + a.dump());
    axes.push_back(*axis);
  }
  return axes;
}

TaskNode parseNode(const json& j) {
  if (!j.is_object() || j.size() < 1) throw ScenarioError("task node must be an object");
  TaskNode n;
  if (j.contains("axes")) n.axes = parseAxes(j["axes"]);
  for (const char* type : {"p2p", "p2l", "l2l", "par"}) {
    if (!j.contains(type)) continue;
    const json& ops = j[type];
    if (!ops.is_array() || ops.size() != 2)
      throw ScenarioError(std::string(type) + " takes two operands");
    const ConstraintType t = *parseConstraintType(type);
    const bool firstLine = t == ConstraintType::LineToLine || t == ConstraintType::Parallel;
    const bool secondLine = t != ConstraintType::PointToPoint;
    n.kind = TaskNode::Kind::Constraint;
    try {
      n.constraint = ConstraintSpec::make(t, parseOperand(ops[0], firstLine),
                                          parseOperand(ops[1], secondLine));
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(e.what());
    }
    n.constraint.weight = j.value("weight", n.constraint.weight);
    n.constraint.tolerance = j.value("tolerance", 0.0);
    return n;
  }
  if (j.contains("sequence") || j.contains("parallel")) {
    const bool seq = j.contains("sequence");
    n.kind = seq ? TaskNode::Kind::Sequence : TaskNode::Kind::Parallel;
    for (const json& c : j[seq ? "sequence" : "parallel"]) n.children.push_back(parseNode(c));
    if (!seq)
      for (const TaskNode& c : n.children)
        if (c.kind != TaskNode::Kind::Constraint)
          throw ScenarioError("a parallel node holds constraints only");
    return n;
  }
  if (j.contains("approach")) {
    const json& a = j["approach"];
    n.kind = TaskNode::Kind::Approach;
    n.approach.object = a.at("object").get<std::string>();
    const std::string path = a.value("path", "grasp");
    if (path != "grasp" && path != "down") throw ScenarioError("approach path is grasp or down");
    n.approach.path = path == "grasp" ? ApproachOptions::Path::Grasp : ApproachOptions::Path::Down;
    n.approach.reach = a.value("reach", n.approach.reach);
    n.approach.clearance = a.value("clearance", n.approach.clearance);
    n.approach.speed = a.value("speed", n.approach.speed);
    return n;
  }
  if (j.contains("grasp")) {
    n.kind = TaskNode::Kind::Grasp;
    return n;
  }
  if (j.contains("release")) {
    n.kind = TaskNode::Kind::Release;
    return n;
  }
  if (j.contains("retreat")) {
    n.kind = TaskNode::Kind::Retreat;
    const json& r = j["retreat"];
    n.distance = r.value("distance", 0.1);
    if (r.contains("direction")) {
      const json& d = r["direction"];
      if (!d.is_array() || d.size() != 3) throw ScenarioError("retreat direction takes 3 numbers");
      n.direction = {d[0].get<double>(), d[1].get<double>(), d[2].get<double>()};
      if (std::hypot(n.direction[0], n.direction[1], n.direction[2]) < 1e-9)
        throw ScenarioError("retreat direction is zero");
    }
    const std::string frame = r.value("frame", "tool");
    if (frame != "tool" && frame != "base") throw ScenarioError("retreat frame is tool or base");
    n.frame = frame == "base" ? drivers::ReferenceFrame::Base : drivers::ReferenceFrame::Tool;
    return n;
  }
  throw ScenarioError("unknown task node " + j.dump());
}

void parseController(const json& c, ControllerOptions& o) {
  if (c.contains("axes")) o.axes = parseAxes(c["axes"]);
  o.rate = c.value("rate", o.rate);
  o.velocityGain = c.value("velocity_gain", o.velocityGain);
  o.waypointGain = c.value("waypoint_gain", o.waypointGain);
  o.damping = c.value("damping", o.damping);
  o.tolerance = c.value("tolerance", o.tolerance);
  o.convergedFrames = c.value("converged_frames", o.convergedFrames);
  o.timeout = c.value("timeout", o.timeout);
  o.maxLinearSpeed = c.value("max_linear_speed", o.maxLinearSpeed);
  o.maxAngularSpeed = c.value("max_angular_speed", o.maxAngularSpeed);
  o.maxLinearStep = c.value("max_linear_step", o.maxLinearStep);
  o.maxAngularStep = c.value("max_angular_step", o.maxAngularStep);
  o.exploreLinear = c.value("explore_linear", o.exploreLinear);
  o.exploreAngular = c.value("explore_angular", o.exploreAngular);
  o.broydenAlpha = c.value("broyden_alpha", o.broydenAlpha);
}

std::string resolveScene(const Scenario& s, const std::string& scenesDir) {
  namespace fs = std::filesystem;
  const fs::path p(s.scene);
  if (p.is_absolute() || fs::exists(p)) return p.string();
  for (const std::string& dir : {scenesDir, defaultScenesDir()})
    if (!dir.empty() && fs::exists(fs::path(dir) / p)) return (fs::path(dir) / p).string();
  throw ScenarioError("scene " + s.scene + " not found");
}

/// Runs one node to completion; appends records; returns its status.
class ScriptRunner {
 public:
  ScriptRunner(ActionContext ctx, const ControllerOptions& options, ScenarioResult& result,
               std::string recordDir)
      : ctx_(ctx), options_(options), result_(result), recordDir_(std::move(recordDir)) {}

  StepStatus run(const TaskNode& n) {
    switch (n.kind) {
      case TaskNode::Kind::Sequence:
        for (const TaskNode& c : n.children)
          if (run(c) != StepStatus::Success) return StepStatus::Failure;
        return StepStatus::Success;
      case TaskNode::Kind::Parallel:
      case TaskNode::Kind::Constraint: {
        std::vector<ConstraintSpec> cs;
        if (n.kind == TaskNode::Kind::Constraint) cs.push_back(n.constraint);
        for (const TaskNode& c : n.children) cs.push_back(c.constraint);
        ControllerOptions o = options_;
        if (!n.axes.empty()) o.axes = n.axes;
        // As the executor's robot session does: remember the gripper while it holds nothing,
        // use those pixels while it holds something (the held object hides the fingers).
        if (holdingSomething(ctx_.robot))
          gripper_.fixHeld(cs, ctx_.camera, ctx_.perception);
        else
          gripper_.capture(ctx_.camera, ctx_.perception);
        ServoAction a(ctx_, cs, o);
        const StepStatus s = drive(a, [&] { return a.report().error; });
        result_.steps.back().singularValues = a.report().singularValues;
        result_.steps.back().prunedRows = a.report().prunedRows;
        result_.steps.back().rank = a.report().rank;
        result_.steps.back().axes = static_cast<int>(o.axes.size());
        return s;
      }
      case TaskNode::Kind::Approach: {
        ApproachAction a(ctx_, n.approach);
        return drive(a, [] { return std::vector<double>{}; });
      }
      case TaskNode::Kind::Grasp: {
        GraspAction a(ctx_);
        return drive(a, [] { return std::vector<double>{}; });
      }
      case TaskNode::Kind::Release: {
        ReleaseAction a(ctx_);
        return drive(a, [] { return std::vector<double>{}; });
      }
      case TaskNode::Kind::Retreat: {
        RetreatAction a(ctx_, n.distance, n.direction, n.frame);
        return drive(a, [] { return std::vector<double>{}; });
      }
    }
    return StepStatus::Failure;
  }

 private:
  template <typename ErrorFn>
  StepStatus drive(Action& a, ErrorFn error) {
    const double t0 = ctx_.clock.now();
    a.start();
    StepStatus s;
    while ((s = a.step()) == StepStatus::Running) {
      record();
      ctx_.clock.sleepFor(options_.mode == ControlMode::Velocity ? 1.0 / options_.rate : 0.01);
    }
    record();
    result_.steps.push_back({a.name(), s, a.reason(), ctx_.clock.now() - t0, error()});
    if (s != StepStatus::Success && result_.reason.empty())
      result_.reason = a.name() + ": " + a.reason();
    return s;
  }

  void record() {
    if (recordDir_.empty()) return;
    const drivers::Frame f = ctx_.camera.grab();
    if (f.sequence == lastRecorded_ || f.color.empty()) return;
    lastRecorded_ = f.sequence;
    char name[32];
    std::snprintf(name, sizeof name, "%05ld.png", f.sequence);
    cv::imwrite((std::filesystem::path(recordDir_) / name).string(), f.color);
  }

  ActionContext ctx_;
  const ControllerOptions& options_;
  ScenarioResult& result_;
  std::string recordDir_;
  long lastRecorded_ = -1;
  GripperMemory gripper_;
};
}  // namespace

std::string defaultScenesDir() {
#ifdef RKG_DEFAULT_SCENES_DIR
  return RKG_DEFAULT_SCENES_DIR;
#else
  return "drivers/scenes";
#endif
}

std::string TaskNode::describe() const {
  switch (kind) {
    case Kind::Sequence:
      return "sequence";
    case Kind::Parallel:
      return "parallel";
    case Kind::Constraint:
      return constraint.describe();
    case Kind::Approach:
      return "approach(" + approach.object + ")";
    case Kind::Grasp:
      return "grasp";
    case Kind::Release:
      return "release";
    case Kind::Retreat:
      return "retreat";
  }
  return "?";
}

Scenario Scenario::fromJson(const std::string& text, const std::string& baseDir) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw ScenarioError(std::string("scenario is not valid JSON: ") + e.what());
  }
  Scenario s;
  try {
    s.name = doc.value("name", "scenario");
    s.scene = doc.at("scene").get<std::string>();
    namespace fs = std::filesystem;
    if (fs::path(s.scene).is_relative() && fs::exists(fs::path(baseDir) / s.scene))
      s.scene = (fs::path(baseDir) / s.scene).string();
    if (doc.contains("mode")) {
      const auto m = parseControlMode(doc["mode"].get<std::string>());
      if (!m) throw ScenarioError("mode is velocity or waypoint");
      s.controller.mode = *m;
    }
    if (doc.contains("controller")) parseController(doc["controller"], s.controller);
    for (const json& o : doc.value("objects", json::array())) {
      if (o.is_string()) {
        s.objectNames.push_back(o.get<std::string>());
        continue;
      }
      // What the task says about the object: a colour name (or, for a calibrated camera, an
      // RGB colour to look for), never the simulator's definition of it.
      perception::ObjectModel m;
      m.name = o.at("name").get<std::string>();
      if (o.contains("color")) {
        try {
          m = perception::modelFor({m.name, o["color"].get<std::string>(), o.value("shape", "")});
        } catch (const std::invalid_argument& e) {
          throw ScenarioError(e.what());
        }
      } else {
        const json& rgb = o.at("rgb");
        m.color = perception::ColorModel::fromRgb(rgb[0].get<int>(), rgb[1].get<int>(),
                                                  rgb[2].get<int>(), o.value("hue_tolerance", 9));
      }
      s.objects.push_back(m);
      s.objectNames.push_back(m.name);
    }
    s.task = parseNode(doc.at("task"));
    if (doc.contains("expect")) {
      const json& e = doc["expect"];
      s.expect.held = e.value("held", "");
      if (e.contains("inside")) {
        const json& in = e["inside"];
        if (in.at(0).is_array()) {
          for (const json& pair : in)
            s.expect.moreInside.emplace_back(pair.at(0).get<std::string>(),
                                             pair.at(1).get<std::string>());
          s.expect.insideObject = s.expect.moreInside.front().first;
          s.expect.insideContainer = s.expect.moreInside.front().second;
          s.expect.moreInside.erase(s.expect.moreInside.begin());
        } else {
          s.expect.insideObject = in.at(0).get<std::string>();
          s.expect.insideContainer = in.at(1).get<std::string>();
        }
      }
    }
  } catch (const json::exception& e) {
    throw ScenarioError(std::string("scenario field error: ") + e.what());
  }
  return s;
}

Scenario Scenario::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError("cannot open scenario " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return fromJson(ss.str(), std::filesystem::path(path).parent_path().string());
}

ScenarioResult runScenario(const Scenario& scenario, const RunOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  drivers::WorkcellOptions wo;
  wo.driver = options.driver;
  wo.scene = resolveScene(scenario, options.scenesDir);
  wo.seed = options.seed;
  std::unique_ptr<drivers::Workcell> cell = drivers::openWorkcell(wo);
  // Perception models: given in the scenario, else what the knowledge base says about the
  // object (perception/object_description.h), never the simulator's object definitions.
  std::vector<perception::ObjectModel> models = scenario.objects;
  for (const std::string& name : scenario.objectNames) {
    bool given = false;
    for (const auto& m : models) given = given || m.name == name;
    if (given) continue;
    const auto described = perception::describeObject(name);
    if (!described) throw ScenarioError("scenario object " + name + " is described nowhere");
    models.push_back(perception::modelFor(*described));
  }
  perception::Perception perception(models);
  ControllerOptions controller = scenario.controller;
  if (options.mode) controller.mode = *options.mode;
  ActionContext ctx{cell->robot(), cell->camera(), cell->clock(), perception};
  const drivers::SceneTruth* truth = cell->truth();
  if (truth == nullptr) throw ScenarioError("scenarios need a simulator (ground truth to check)");

  ScenarioResult r;
  r.simulator = cell->driverName();
  const long ticks0 = cell->steps();
  if (!options.recordDir.empty()) std::filesystem::create_directories(options.recordDir);
  ScriptRunner runner(ctx, controller, r, options.recordDir);
  r.scriptSucceeded = runner.run(scenario.task) == StepStatus::Success;
  r.virtualSeconds = cell->clock().now();
  r.ticks = cell->steps() - ticks0;
  r.held = truth->heldObject();
  bool ok = r.scriptSucceeded;
  if (!scenario.expect.held.empty() && r.held != scenario.expect.held) {
    ok = false;
    if (r.reason.empty()) r.reason = "expected to hold " + scenario.expect.held;
  }
  if (!scenario.expect.insideObject.empty()) {
    r.containerOfExpected = truth->containerOf(scenario.expect.insideObject);
    if (!truth->isInside(scenario.expect.insideObject, scenario.expect.insideContainer) ||
        r.held == scenario.expect.insideObject) {
      ok = false;
      if (r.reason.empty())
        r.reason =
            scenario.expect.insideObject + " is not inside " + scenario.expect.insideContainer;
    }
  }
  for (const auto& [object, container] : scenario.expect.moreInside)
    if (!truth->isInside(object, container) || r.held == object) {
      ok = false;
      if (r.reason.empty()) r.reason = object + " is not inside " + container;
    }
  r.success = ok;
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

std::string ScenarioResult::toJson() const {
  json j;
  j["success"] = success;
  j["simulator"] = simulator;
  j["script_succeeded"] = scriptSucceeded;
  j["reason"] = reason;
  j["virtual_seconds"] = virtualSeconds;
  j["ticks"] = ticks;
  j["wall_seconds"] = wallSeconds;
  j["held"] = held;
  json steps = json::array();
  for (const StepRecord& s : this->steps)
    steps.push_back({{"name", s.name},
                     {"status", stepStatusName(s.status)},
                     {"reason", s.reason},
                     {"seconds", s.seconds},
                     {"final_error", s.finalError}});
  for (std::size_t i = 0; i < this->steps.size(); ++i)
    if (!this->steps[i].singularValues.empty()) {
      steps[i]["singular_values"] = this->steps[i].singularValues;
      steps[i]["pruned_rows"] = this->steps[i].prunedRows;
      steps[i]["rank"] = this->steps[i].rank;
      steps[i]["axes"] = this->steps[i].axes;
    }
  j["steps"] = steps;
  return j.dump();
}

}  // namespace rkg::executor::control
