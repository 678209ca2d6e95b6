// SPDX-License-Identifier: MIT
// The node registry: built-in types, validation of descriptions, and tree construction.
#include "executor/bt/registry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "executor/bt/detail/control.h"
#include "executor/bt/detail/decorators.h"
#include "executor/bt/errors.h"

namespace rkg::executor::bt {
namespace {

std::string describeNode(const NodeSpec& spec, const std::string& path) {
  if (!spec.name.empty()) return "node '" + spec.name + "' (" + spec.type + ")";
  return "node " + (spec.type.empty() ? std::string("<no type>") : spec.type) + " at " + path;
}

std::string joined(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string out;
  for (const std::string& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

void checkArity(const NodeType& type, const NodeSpec& spec, const std::string& where) {
  const std::size_t n = spec.children.size();
  switch (type.kind) {
    case NodeKind::Action:
    case NodeKind::Condition:
      if (n != 0) {
        throw BuildError(where + ": " + std::string(toString(type.kind)) +
                         " nodes take no children, got " + std::to_string(n));
      }
      break;
    case NodeKind::Decorator:
      if (n != 1) {
        throw BuildError(where + ": a decorator takes exactly one child, got " + std::to_string(n));
      }
      break;
    case NodeKind::Control:
      if (n == 0) throw BuildError(where + ": a control node needs at least one child");
      break;
  }
}

std::size_t resolveThreshold(const NodeSpec& spec, std::string_view param, std::int64_t fallback) {
  const auto n = static_cast<std::int64_t>(spec.children.size());
  const std::int64_t raw = spec.params.getInt(param, fallback);
  const std::int64_t t = raw < 0 ? n + 1 + raw : raw;
  if (t < 1 || t > n) {
    throw BuildError("parameter '" + std::string(param) + "' is " + std::to_string(raw) +
                     ", which is outside 1.." + std::to_string(n) + " for " + std::to_string(n) +
                     " children");
  }
  return static_cast<std::size_t>(t);
}

std::int64_t requireCount(const NodeSpec& spec, std::string_view param) {
  const std::optional<std::int64_t> v = spec.params.getInt(param);
  if (!v) throw BuildError("parameter '" + std::string(param) + "' is required");
  if (*v == 0 || *v < -1) {
    throw BuildError("parameter '" + std::string(param) + "' must be positive or -1, got " +
                     std::to_string(*v));
  }
  return *v;
}

NodeType control(std::string name, std::string rdfClass, std::string summary, NodeBuilder build,
                 std::vector<ParamSpec> params = {}) {
  return {std::move(name),   NodeKind::Control, std::move(rdfClass),
          std::move(params), std::move(build),  std::move(summary)};
}

NodeType decorator(std::string name, std::string rdfClass, std::string summary, NodeBuilder build,
                   std::vector<ParamSpec> params = {}) {
  return {std::move(name),   NodeKind::Decorator, std::move(rdfClass),
          std::move(params), std::move(build),    std::move(summary)};
}

ParamSpec integer(std::string name, std::optional<double> min, bool required, std::string summary) {
  return {std::move(name), ParamType::Integer, required, min, std::nullopt,
          false,           std::move(summary)};
}

/// A positive number of milliseconds; the upper bound keeps the duration representable in
/// nanoseconds (about 290 years).
ParamSpec milliseconds(std::string name, std::string summary) {
  return {std::move(name), ParamType::Number, true, 0.0, 9e12, true, std::move(summary)};
}

Clock::Duration durationOf(const NodeSpec& spec, std::string_view param) {
  return std::chrono::duration_cast<Clock::Duration>(
      std::chrono::duration<double, std::milli>(*spec.params.getDouble(param)));
}

std::string formatBound(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

/// Running until `duration` of the tree's clock has passed since its run started, then
/// Success (the virtual clock's time in simulation).
class SleepAction final : public StatefulAction {
 public:
  explicit SleepAction(Clock::Duration duration) : duration_(duration) {}
  Status onStart(TickContext& ctx) override {
    until_ = ctx.now() + duration_;
    return Status::Running;
  }
  Status onRunning(TickContext& ctx) override {
    return ctx.now() >= until_ ? Status::Success : Status::Running;
  }
  void onHalted(TickContext&) override {}

 private:
  Clock::Duration duration_;
  Clock::TimePoint until_{};
};

}  // namespace

NodeRegistry NodeRegistry::withBuiltins() {
  using detail::ChainNode;
  NodeRegistry r;
  r.add(
      control("Sequence", "SequenceNodeEvent",
              "ticks children in order while they succeed; resumes a running child",
              [](const NodeSpec&) { return std::make_unique<ChainNode>(Status::Success, false); }));
  r.add(
      control("ReactiveSequence", "SequenceNodeEvent",
              "ticks children in order while they succeed, from the first one every tick",
              [](const NodeSpec&) { return std::make_unique<ChainNode>(Status::Success, true); }));
  r.add(
      control("Fallback", "FallbackNodeEvent",
              "ticks children in order until one succeeds; resumes a running child",
              [](const NodeSpec&) { return std::make_unique<ChainNode>(Status::Failure, false); }));
  r.add(
      control("ReactiveFallback", "FallbackNodeEvent",
              "ticks children in order until one succeeds, from the first one every tick",
              [](const NodeSpec&) { return std::make_unique<ChainNode>(Status::Failure, true); }));
  r.add(control("Parallel", "ParallelNodeEvent",
                "ticks all children; success and failure thresholds",
                [](const NodeSpec& spec) {
                  return std::make_unique<detail::ParallelNode>(
                      resolveThreshold(spec, "successThreshold", -1),
                      resolveThreshold(spec, "failureThreshold", 1));
                },
                {integer("successThreshold", std::nullopt, false,
                         "children that must succeed (-1: all; t < 0: childCount + 1 + t)"),
                 integer("failureThreshold", std::nullopt, false,
                         "children whose failure fails the node (default 1)")}));

  r.add(decorator("Inverter", "InverterNodeEvent", "turns Success into Failure and back",
                  [](const NodeSpec&) { return std::make_unique<detail::InverterNode>(); }));
  r.add(decorator(
      "ForceSuccess", "ForceSuccessNodeEvent", "Success whenever the child completes",
      [](const NodeSpec&) { return std::make_unique<detail::ForceStatusNode>(Status::Success); }));
  r.add(decorator(
      "ForceFailure", "ForceFailureNodeEvent", "Failure whenever the child completes",
      [](const NodeSpec&) { return std::make_unique<detail::ForceStatusNode>(Status::Failure); }));
  r.add(decorator("Retry", "RetryNodeEvent",
                  "reruns a failed child, up to numAttempts runs (-1: unlimited)",
                  [](const NodeSpec& spec) {
                    return std::make_unique<detail::RetryNode>(requireCount(spec, "numAttempts"));
                  },
                  {integer("numAttempts", -1, true, "runs in all, -1: unlimited")}));
  r.add(decorator("Repeat", "RepeatNodeEvent",
                  "reruns a successful child, numCycles runs in all (-1: forever)",
                  [](const NodeSpec& spec) {
                    return std::make_unique<detail::RepeatNode>(requireCount(spec, "numCycles"));
                  },
                  {integer("numCycles", -1, true, "runs in all, -1: forever")}));
  r.add(decorator("Timeout", "TimeoutNodeEvent",
                  "fails and halts the child when it runs longer than timeoutMs",
                  [](const NodeSpec& spec) {
                    return std::make_unique<detail::TimeoutNode>(durationOf(spec, "timeoutMs"));
                  },
                  {milliseconds("timeoutMs", "the longest run of the child")}));

  r.addStatefulAction(
      "Sleep",
      [](const NodeSpec& spec) {
        return std::make_unique<SleepAction>(durationOf(spec, "sleepMs"));
      },
      NodeManifest{"", std::vector<ParamSpec>{milliseconds("sleepMs", "how long it runs")},
                   "Running for sleepMs of the tree's clock, then Success"});
  r.addAction(
      "AlwaysSuccess", [](TickContext&, const NodeParams&) { return Status::Success; }, {},
      std::vector<std::string>{});
  r.addAction(
      "AlwaysFailure", [](TickContext&, const NodeParams&) { return Status::Failure; }, {},
      std::vector<std::string>{});
  return r;
}

std::string_view toString(ParamType type) {
  switch (type) {
    case ParamType::String:
      return "a string";
    case ParamType::Integer:
      return "an integer";
    case ParamType::Number:
      return "a number";
    case ParamType::Boolean:
      return "true or false";
  }
  return "a string";
}

std::vector<ParamSpec> stringParams(const std::vector<std::string>& names) {
  std::vector<ParamSpec> out;
  out.reserve(names.size());
  for (const std::string& n : names) out.push_back(ParamSpec{n});
  return out;
}

const ParamSpec* NodeType::parameter(std::string_view param) const {
  if (!parameters) return nullptr;
  for (const ParamSpec& p : *parameters)
    if (p.name == param) return &p;
  return nullptr;
}

std::string_view genericClass(NodeKind kind) {
  switch (kind) {
    case NodeKind::Action:
      return "ActionNodeEvent";
    case NodeKind::Condition:
      return "ConditionNodeEvent";
    case NodeKind::Decorator:
      return "DecoratorNodeEvent";
    case NodeKind::Control:
      return "ControlNodeEvent";
  }
  return "ActionNodeEvent";
}

void NodeRegistry::checkValue(const ParamSpec& param, const std::string& value) {
  NodeParams one;
  one.set(param.name, value);
  std::optional<double> number;
  switch (param.type) {
    case ParamType::String:
      return;
    case ParamType::Boolean:
      (void)one.getBool(param.name);
      return;
    case ParamType::Integer:
      number = static_cast<double>(*one.getInt(param.name));
      break;
    case ParamType::Number:
      number = *one.getDouble(param.name);
      if (!std::isfinite(*number))
        throw BuildError("parameter '" + param.name + "' must be a finite number, got '" + value +
                         "'");
      break;
  }
  const bool low =
      param.min && (param.minExclusive ? !(*number > *param.min) : !(*number >= *param.min));
  const bool high = param.max && !(*number <= *param.max);
  if (low || high) {
    std::string range;
    if (param.min) range += (param.minExclusive ? "> " : ">= ") + formatBound(*param.min);
    if (param.max) range += (range.empty() ? "<= " : " and <= ") + formatBound(*param.max);
    throw BuildError("parameter '" + param.name + "' must be " + range + ", got '" + value + "'");
  }
}

void NodeRegistry::add(NodeType type) {
  if (type.name.empty()) throw BtError("a node type needs a name");
  if (!type.build) throw BtError("node type '" + type.name + "' has no builder");
  if (types_.find(type.name) != types_.end()) {
    throw BtError("node type '" + type.name + "' is already registered");
  }
  if (type.parameters) {
    std::set<std::string_view> seen;
    for (const ParamSpec& p : *type.parameters)
      if (!seen.insert(p.name).second)
        throw BtError("node type '" + type.name + "' declares parameter '" + p.name + "' twice");
  }
  if (type.rdfClass.empty()) type.rdfClass = std::string(genericClass(type.kind));
  std::string name = type.name;
  order_.push_back(name);
  types_.emplace(std::move(name), std::move(type));
}

const NodeType* NodeRegistry::typeOfClass(std::string_view rdfClass) const {
  for (NodeKind k : {NodeKind::Action, NodeKind::Condition, NodeKind::Decorator, NodeKind::Control})
    if (rdfClass == genericClass(k)) return nullptr;
  for (const std::string& name : order_) {
    const NodeType* t = find(name);
    if (t->rdfClass == rdfClass) return t;
  }
  return nullptr;
}

void NodeRegistry::addCondition(std::string name, ConditionNode::Predicate predicate,
                                std::optional<std::vector<std::string>> parameters) {
  std::optional<std::vector<ParamSpec>> params;
  if (parameters) params = stringParams(*parameters);
  add({std::move(name), NodeKind::Condition, "", std::move(params),
       [predicate = std::move(predicate)](const NodeSpec&) {
         return std::make_unique<ConditionNode>(predicate);
       },
       "condition"});
}

void NodeRegistry::addAction(std::string name, ActionNode::TickFn tick, ActionNode::HaltFn halt,
                             std::optional<std::vector<std::string>> parameters) {
  std::optional<std::vector<ParamSpec>> params;
  if (parameters) params = stringParams(*parameters);
  add({std::move(name), NodeKind::Action, "", std::move(params),
       [tick = std::move(tick), halt = std::move(halt)](const NodeSpec&) {
         return std::make_unique<ActionNode>(tick, halt);
       },
       "action"});
}

void NodeRegistry::addStatefulAction(
    std::string name, std::function<std::unique_ptr<StatefulAction>(const NodeSpec&)> make,
    std::optional<std::vector<std::string>> parameters) {
  NodeManifest manifest;
  if (parameters) manifest.parameters = stringParams(*parameters);
  manifest.summary = "stateful action";
  addStatefulAction(std::move(name), std::move(make), std::move(manifest));
}

void NodeRegistry::addStatefulAction(
    std::string name, std::function<std::unique_ptr<StatefulAction>(const NodeSpec&)> make,
    NodeManifest manifest) {
  add({std::move(name), NodeKind::Action, std::move(manifest.rdfClass),
       std::move(manifest.parameters),
       [make = std::move(make)](const NodeSpec& spec) -> std::unique_ptr<Node> {
         std::unique_ptr<StatefulAction> action = make(spec);
         if (!action) throw BuildError("the factory made no action");
         return std::make_unique<StatefulActionNode>(std::move(action));
       },
       manifest.summary.empty() ? "stateful action" : std::move(manifest.summary)});
}

const NodeType* NodeRegistry::find(std::string_view name) const {
  auto it = types_.find(name);
  return it == types_.end() ? nullptr : &it->second;
}

std::vector<std::string> NodeRegistry::typeNames() const {
  std::vector<std::string> out;
  out.reserve(types_.size());
  for (const auto& [name, type] : types_) out.push_back(name);
  return out;
}

Tree NodeRegistry::build(const NodeSpec& root, TreeOptions options) const {
  checkLimits(root, limits_);  // before recursing
  std::vector<const Node*> nodes;
  std::unique_ptr<Node> top = buildNode(root, "/", nullptr, 0, 1, nodes);
  std::set<std::string_view> names;
  for (const Node* n : nodes) {
    if (!names.insert(n->name()).second) {
      throw BuildError("node name '" + n->name() + "' is used twice");
    }
  }
  return Tree(std::move(top), std::move(nodes), options);
}

std::unique_ptr<Node> NodeRegistry::buildNode(const NodeSpec& spec, const std::string& path,
                                              Node* parent, std::uint32_t childIndex,
                                              std::size_t depth,
                                              std::vector<const Node*>& nodes) const {
  if (depth > limits_.maxDepth) throw TreeLimitExceeded(depthLimitMessage(limits_));
  if (nodes.size() >= limits_.maxNodes) throw TreeLimitExceeded(nodeLimitMessage(limits_));
  const std::string where = describeNode(spec, path);
  const NodeType* type = find(spec.type);
  if (type == nullptr) throw BuildError(where + ": unknown node type '" + spec.type + "'");
  checkArity(*type, spec, where);
  if (type->parameters) {
    for (const auto& [key, value] : spec.params.entries()) {
      const ParamSpec* param = type->parameter(key);
      if (param == nullptr) {
        std::vector<std::string> allowed;
        for (const ParamSpec& p : *type->parameters) allowed.push_back(p.name);
        throw BuildError(where + ": unknown parameter '" + key + "' (" + spec.type +
                         " accepts: " + joined(allowed) + ")");
      }
      try {
        checkValue(*param, value);
      } catch (const BuildError& e) {
        throw BuildError(where + ": " + e.what());
      }
    }
    for (const ParamSpec& p : *type->parameters)
      if (p.required && !spec.params.has(p.name))
        throw BuildError(where + ": parameter '" + p.name + "' is required");
  }
  std::unique_ptr<Node> node;
  try {
    node = type->build(spec);
  } catch (const BuildError& e) {
    throw BuildError(where + ": " + e.what());
  }
  if (!node) throw BuildError(where + ": the builder of '" + spec.type + "' made no node");
  if (node->kind() != type->kind) {
    throw BtError("node type '" + spec.type + "' is registered as " +
                  std::string(toString(type->kind)) + " but builds a " +
                  std::string(toString(node->kind())));
  }
  node->id_ = static_cast<NodeId>(nodes.size());
  node->parent_ = parent;
  node->childIndex_ = childIndex;
  node->type_ = spec.type;
  node->name_ = spec.name.empty() ? spec.type + "_" + std::to_string(node->id_) : spec.name;
  node->params_ = spec.params;
  nodes.push_back(node.get());
  node->children_.reserve(spec.children.size());
  for (std::size_t i = 0; i < spec.children.size(); ++i) {
    const std::string childPath = (path == "/" ? "/" : path + "/") + std::to_string(i);
    node->children_.push_back(buildNode(spec.children[i], childPath, node.get(),
                                        static_cast<std::uint32_t>(i), depth + 1, nodes));
  }
  return node;
}

}  // namespace rkg::executor::bt
