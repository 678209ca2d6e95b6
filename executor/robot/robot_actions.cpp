// SPDX-License-Identifier: MIT
// Robot action nodes: parameters parsed at build time, actions started, polled and halted
// through the RobotSession, which alone moves the world.
#include "executor/robot/robot_actions.h"

#include <array>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "executor/bt/errors.h"

namespace rkg::executor::robot {

namespace {

using control::ConstraintSpec;
using control::ConstraintType;
using control::Operand;
using control::StepStatus;

/// A failed action: the node turns it into Failure with this message as its lastError.
class RobotActionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::vector<std::string> split(std::string_view s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep || (sep == ' ' && (c == '\t' || c == '\n'))) {
      if (!cur.empty()) out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

double number(const std::string& s, std::string_view what) {
  double v = 0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc{} || end != s.data() + s.size())
    throw bt::BuildError(std::string(what) + ": \"" + s + "\" is not a number");
  return v;
}

Operand parseOperand(const std::string& token, bool line) {
  if (const auto dot = token.find('.'); dot != std::string::npos && dot > 0 &&
                                        (token[0] < '0' || token[0] > '9') && token[0] != '-') {
    if (dot + 1 == token.size())
      throw bt::BuildError("points: \"" + token + "\" must be object.feature");
    return line ? Operand::line(token.substr(0, dot), token.substr(dot + 1))
                : Operand::point(token.substr(0, dot), token.substr(dot + 1));
  }
  const std::vector<std::string> xs = split(token, ',');
  if (!line && xs.size() == 2)
    return Operand::fixedPoint({number(xs[0], "points"), number(xs[1], "points")});
  if (line && xs.size() == 4)
    return Operand::fixedLine({number(xs[0], "points"), number(xs[1], "points")},
                              {number(xs[2], "points"), number(xs[3], "points")});
  throw bt::BuildError("points: \"" + token + "\" is not object.feature or a fixed " +
                       (line ? "line u1,v1,u2,v2" : "pixel u,v"));
}

std::string formatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string formatOperand(const Operand& o) {
  if (o.feature) return o.feature->object + "." + o.feature->feature;
  std::string s;
  for (const perception::Point2& p : o.pixels)
    s += (s.empty() ? "" : ",") + formatNumber(p.u) + "," + formatNumber(p.v);
  return s;
}

std::optional<double> optionalDouble(const bt::NodeParams& p, std::string_view name) {
  return p.getDouble(name);
}

double positive(const bt::NodeParams& p, std::string_view name, double fallback) {
  const double v = p.getDouble(name, fallback);
  if (!(v > 0)) throw bt::BuildError("parameter '" + std::string(name) + "' must be positive");
  return v;
}

std::string nodeName(const bt::NodeSpec& spec) { return spec.name.empty() ? spec.type : spec.name; }

/// A node whose action the session runs: start on the first tick, poll on the later ones.
class SessionAction final : public bt::StatefulAction {
 public:
  using Starter = std::function<RobotSession::ActionId()>;
  SessionAction(RobotSession& session, Starter start)
      : session_(session), start_(std::move(start)) {}

  bt::Status onStart(bt::TickContext&) override {
    id_ = start_();
    return poll();
  }
  bt::Status onRunning(bt::TickContext&) override { return poll(); }
  void onHalted(bt::TickContext&) override {
    if (id_) session_.halt(*id_);
    id_.reset();
  }

 private:
  bt::Status poll() {
    const RobotSession::ActionState s = session_.state(*id_);
    if (s.status == StepStatus::Running) return bt::Status::Running;
    session_.halt(*id_);  // forgets the finished action
    id_.reset();
    if (s.status == StepStatus::Success) return bt::Status::Success;
    throw RobotActionError(s.reason.empty() ? "failed" : s.reason);
  }

  RobotSession& session_;
  Starter start_;
  std::optional<RobotSession::ActionId> id_;
};

std::unique_ptr<bt::StatefulAction> makeServo(RobotSession& session, const bt::NodeSpec& spec) {
  const bt::NodeParams& p = spec.params;
  const auto type = p.getString("constraint");
  if (!type) throw bt::BuildError("parameter 'constraint' (p2p, p2l, l2l or par) is required");
  const auto points = p.getString("points");
  if (!points) throw bt::BuildError("parameter 'points' (two operands) is required");
  ConstraintSpec c = parseConstraint(*type, *points);
  if (auto t = optionalDouble(p, "tolerance")) {
    if (!(*t > 0)) throw bt::BuildError("parameter 'tolerance' must be positive");
    c.tolerance = *t;
  }
  if (auto w = optionalDouble(p, "weight")) {
    if (!(*w > 0)) throw bt::BuildError("parameter 'weight' must be positive");
    c.weight = *w;
  }
  RobotSession::ServoSettings settings;
  if (auto axes = p.getString("axes")) {
    for (const std::string& a : split(*axes, ' ')) {
      const auto axis = control::parseMotorAxis(a);
      if (!axis) throw bt::BuildError("parameter 'axes': unknown axis \"" + a + "\"");
      settings.axes.push_back(*axis);
    }
  }
  if (p.has("timeout")) settings.timeout = positive(p, "timeout", 1);
  const std::string name = nodeName(spec);
  return std::make_unique<SessionAction>(
      session, [&session, name, c, settings] { return session.startServo(name, {c}, settings); });
}

std::unique_ptr<bt::StatefulAction> makeApproach(RobotSession& session, const bt::NodeSpec& spec) {
  const bt::NodeParams& p = spec.params;
  const auto object = p.getString("object");
  if (!object || object->empty()) throw bt::BuildError("parameter 'object' is required");
  const std::string path = p.getString("path", "auto");
  if (path != "auto" && path != "grasp" && path != "down")
    throw bt::BuildError("parameter 'path' is grasp or down");
  control::ApproachOptions base;
  base.object = std::string(*object);
  const std::optional<double> reach = optionalDouble(p, "reach");
  base.clearance = p.getDouble("clearance", base.clearance);
  base.speed = positive(p, "speed", base.speed);
  const std::string name = nodeName(spec);
  return std::make_unique<SessionAction>(session, [&session, name, base, path, reach] {
    return session.startPrimitive(
        name, "approach(" + base.object + ")", [&session, base, path, reach](const auto& ctx) {
          control::ApproachOptions o = base;
          const bool down = path == "down" || (path == "auto" && session.holding());
          o.path =
              down ? control::ApproachOptions::Path::Down : control::ApproachOptions::Path::Grasp;
          if (reach) {
            o.reach = *reach;
          } else if (down) {
            o.reach = -(session.heldExtent() + 0.035);
          } else {
            const std::optional<double> h = session.objectHeight(o.object);
            o.reach = std::max(0.01, h ? *h / 2 : 0.0);
            if (h) session.setHeldExtent(std::max(0.0, *h - o.reach));
          }
          return std::make_unique<control::ApproachAction>(ctx, o);
        });
  });
}

std::unique_ptr<bt::StatefulAction> makeGrasp(RobotSession& session, const bt::NodeSpec& spec) {
  const std::string name = nodeName(spec);
  return std::make_unique<SessionAction>(session, [&session, name] {
    return session.startPrimitive(
        name, "grasp", [](const auto& ctx) { return std::make_unique<control::GraspAction>(ctx); });
  });
}

std::unique_ptr<bt::StatefulAction> makeRelease(RobotSession& session, const bt::NodeSpec& spec) {
  const std::string name = nodeName(spec);
  return std::make_unique<SessionAction>(session, [&session, name] {
    return session.startPrimitive(name, "release", [](const auto& ctx) {
      return std::make_unique<control::ReleaseAction>(ctx);
    });
  });
}

std::unique_ptr<bt::StatefulAction> makeRetreat(RobotSession& session, const bt::NodeSpec& spec) {
  const bt::NodeParams& p = spec.params;
  std::optional<double> distance;
  if (p.has("distance")) distance = positive(p, "distance", 0.1);
  const double speed = positive(p, "speed", 0.1);
  std::array<double, 3> direction{0, 0, -1};
  if (auto d = p.getString("direction")) {
    const std::vector<std::string> xs = split(*d, ' ');
    if (xs.size() != 3) throw bt::BuildError("parameter 'direction' takes three numbers \"x y z\"");
    double norm = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      direction[i] = number(xs[i], "parameter 'direction'");
      norm += direction[i] * direction[i];
    }
    if (!(norm > 1e-12)) throw bt::BuildError("parameter 'direction' is zero");
    for (double& x : direction) x /= std::sqrt(norm);
  }
  const std::string frameName = p.getString("frame", "tool");
  if (frameName != "tool" && frameName != "base")
    throw bt::BuildError("parameter 'frame' is tool or base");
  const drivers::ReferenceFrame frame =
      frameName == "base" ? drivers::ReferenceFrame::Base : drivers::ReferenceFrame::Tool;
  const std::string name = nodeName(spec);
  return std::make_unique<SessionAction>(
      session, [&session, name, distance, speed, direction, frame] {
        return session.startPrimitive(
            name, "retreat", [&session, distance, speed, direction, frame](const auto& ctx) {
              const double d = distance ? *distance : (session.holding() ? 0.2 : 0.1);
              return std::make_unique<control::RetreatAction>(ctx, d, direction, frame, speed);
            });
      });
}

}  // namespace

ConstraintSpec parseConstraint(std::string_view type, std::string_view points) {
  const auto t = control::parseConstraintType(type);
  if (!t)
    throw bt::BuildError("parameter 'constraint': \"" + std::string(type) +
                         "\" is not p2p, p2l, l2l or par");
  const std::vector<std::string> ops = split(points, ' ');
  if (ops.size() != 2)
    throw bt::BuildError("parameter 'points': \"" + std::string(points) +
                         "\" must be two operands");
  const bool firstLine = *t == ConstraintType::LineToLine || *t == ConstraintType::Parallel;
  const bool secondLine = *t != ConstraintType::PointToPoint;
  ConstraintSpec c;
  try {
    c = ConstraintSpec::make(*t, parseOperand(ops[0], firstLine), parseOperand(ops[1], secondLine));
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw bt::BuildError(std::string("parameter 'points': ") + e.what());
  }
  return c;
}

std::string formatPoints(const ConstraintSpec& constraint) {
  return formatOperand(constraint.first) + " " + formatOperand(constraint.second);
}

std::vector<std::string> robotActionTypes() {
  return {"Servo", "ServoConstraint", "Approach", "Grasp", "Release", "Retreat"};
}

void registerRobotActions(bt::NodeRegistry& registry, RobotSession& session) {
  const std::vector<std::string> servo{"constraint", "points",  "tolerance", "weight",
                                       "axes",       "timeout", "targets",   "features"};
  for (const char* name : {"Servo", "ServoConstraint"})
    registry.addStatefulAction(
        name, [&session](const bt::NodeSpec& s) { return makeServo(session, s); }, servo);
  registry.addStatefulAction(
      "Approach", [&session](const bt::NodeSpec& s) { return makeApproach(session, s); },
      std::vector<std::string>{"object", "path", "reach", "clearance", "speed", "targets"});
  registry.addStatefulAction(
      "Grasp", [&session](const bt::NodeSpec& s) { return makeGrasp(session, s); },
      std::vector<std::string>{"object", "targets"});
  registry.addStatefulAction(
      "Release", [&session](const bt::NodeSpec& s) { return makeRelease(session, s); },
      std::vector<std::string>{"object", "targets"});
  registry.addStatefulAction(
      "Retreat", [&session](const bt::NodeSpec& s) { return makeRetreat(session, s); },
      std::vector<std::string>{"distance", "speed", "direction", "frame", "targets"});
}

}  // namespace rkg::executor::robot
