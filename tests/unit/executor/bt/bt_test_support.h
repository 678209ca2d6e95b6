// SPDX-License-Identifier: MIT
// Test fixture for the behaviour-tree engine: scripted actions that count their calls, a
// blackboard flag condition, a virtual clock and an observer that prints every trace.
#pragma once

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "executor/bt/clock.h"
#include "executor/bt/errors.h"
#include "executor/bt/leaves.h"
#include "executor/bt/registry.h"
#include "executor/bt/tree.h"

namespace rkg::executor::bt::test {

/// What a scripted action was asked to do. `script` lists each run's results, one letter per
/// tick (R, S, F), runs separated by '|'; a run's last letter repeats, and the last run
/// repeats for every later run. "RS|F": first run Running then Success, later runs fail.
struct ActionProbe {
  std::string script = "S";
  int starts = 0;
  int runs = 0;   // onRunning calls
  int halts = 0;  // onHalted calls
  int runIndex = -1;
};

class ScriptedAction final : public StatefulAction {
 public:
  explicit ScriptedAction(ActionProbe& probe) : probe_(probe) {}
  Status onStart(TickContext&) override {
    ++probe_.starts;
    ++probe_.runIndex;
    step_ = 0;
    return next();
  }
  Status onRunning(TickContext&) override {
    ++probe_.runs;
    return next();
  }
  void onHalted(TickContext&) override { ++probe_.halts; }

 private:
  Status next() {
    std::vector<std::string> parts(1);
    for (char c : probe_.script) {
      if (c == '|') {
        parts.emplace_back();
      } else {
        parts.back() += c;
      }
    }
    const std::string& run = parts[std::min<std::size_t>(probe_.runIndex, parts.size() - 1)];
    const char c = run[std::min<std::size_t>(step_++, run.size() - 1)];
    return c == 'R' ? Status::Running : c == 'S' ? Status::Success : Status::Failure;
  }
  ActionProbe& probe_;
  std::size_t step_ = 0;
};

/// Prints every tick's trace and every cancellation, and keeps a copy of the last trace.
struct PrintingObserver final : TickObserver {
  std::vector<std::string> ticks;
  std::vector<std::string> cancels;
  std::optional<TickTrace> last;
  void onTick(const TickTrace& trace) override {
    ticks.push_back(trace.toString());
    last = trace;
  }
  void onHalt(const TickTrace& trace) override {
    EXPECT_TRUE(trace.isCancellation());
    cancels.push_back(trace.toString());
  }
};

/// A node description: `N("Sequence", "seq", {children...}, {{"param", "value"}})`.
inline NodeSpec N(std::string type, std::string name, std::vector<NodeSpec> children = {},
                  NodeParams params = {}) {
  return NodeSpec{std::move(type), std::move(name), std::move(params), std::move(children)};
}
/// A scripted action named `name`.
inline NodeSpec A(std::string name, std::string script) {
  return N("Script", std::move(name), {}, {{"script", std::move(script)}});
}
/// A condition reading the blackboard bool `key` (false when absent).
inline NodeSpec C(std::string name, std::string key) {
  return N("Flag", std::move(name), {}, {{"key", std::move(key)}});
}

class BtTest : public ::testing::Test {
 protected:
  BtTest() {
    registry.addStatefulAction(
        "Script",
        [this](const NodeSpec& spec) {
          ActionProbe& p = probes[spec.name];
          p = ActionProbe{};
          p.script = spec.params.getString("script", "S");
          return std::make_unique<ScriptedAction>(p);
        },
        std::vector<std::string>{"script"});
    registry.addCondition(
        "Flag",
        [](TickContext& ctx, const NodeParams& p) {
          return ctx.blackboard().getOr<bool>(p.getString("key", "flag"), false);
        },
        std::vector<std::string>{"key"});
  }

  Tree build(const NodeSpec& spec) { return registry.build(spec, {&clock, &observer}); }

  /// Ticks `n` times, advancing the clock by `period` after each tick; one letter per status.
  std::string run(Tree& tree, int n, Clock::Duration period = std::chrono::seconds(1)) {
    std::string out;
    for (int i = 0; i < n; ++i) {
      const Status s = tree.tick();
      out += s == Status::Running   ? 'R'
             : s == Status::Success ? 'S'
             : s == Status::Failure ? 'F'
                                    : 'I';
      clock.advance(period);
    }
    return out;
  }

  ActionProbe& probe(const std::string& name) { return probes.at(name); }

  NodeRegistry registry = NodeRegistry::withBuiltins();
  std::map<std::string, ActionProbe> probes;
  VirtualClock clock;
  PrintingObserver observer;
};

}  // namespace rkg::executor::bt::test
