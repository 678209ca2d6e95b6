// SPDX-License-Identifier: MIT
// Cost of one root tick of 20- and 50-node trees, with and without a tick observer; the
// engine must sustain 1 kHz ticks (1 ms budget per tick, most of it for the conceptualizer).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "executor/bt/registry.h"

namespace {

using namespace rkg::executor::bt;

/// A long-running action (think: a constraint being servoed): Running forever.
class Servo final : public StatefulAction {
 public:
  Status onStart(TickContext&) override { return Status::Running; }
  Status onRunning(TickContext& ctx) override {
    benchmark::DoNotOptimize(ctx.now());
    return Status::Running;
  }
  void onHalted(TickContext&) override {}
};

/// Copies what a conceptualizer needs from each record into a reused buffer.
class CopyingObserver final : public TickObserver {
 public:
  struct Event {
    NodeId node;
    Status status;
    RecordIndex next;
    RecordIndex concurrentParent;
  };
  void onTick(const TickTrace& trace) override {
    events_.clear();
    for (RecordIndex i = 0; i < trace.records().size(); ++i) {
      events_.push_back(
          {trace[i].nodeId, trace[i].status, trace.routedNext(i), trace.concurrentParent(i)});
    }
    total_ += events_.size();
  }
  std::size_t total() const { return total_; }

 private:
  std::vector<Event> events_;
  std::size_t total_ = 0;
};

NodeRegistry makeRegistry() {
  NodeRegistry r = NodeRegistry::withBuiltins();
  r.addStatefulAction("Servo", [](const NodeSpec&) { return std::make_unique<Servo>(); });
  r.addCondition("Holds", [](TickContext& ctx, const NodeParams&) {
    return ctx.blackboard().getOr<bool>("holds", true);
  });
  r.addCondition("Never", [](TickContext&, const NodeParams&) { return false; });
  return r;
}

/// A parallel root over `branches` of ReactiveSequence(condition, Timeout(servo)), plus a
/// reactive fallback over `failing` failed conditions and a servo: 1 + 4*branches + 2 + failing
/// nodes, every one of them ticked on every tick.
NodeSpec makeTree(int branches, int failing) {
  NodeSpec root{"Parallel", "root", {}, {}};
  for (int b = 0; b < branches; ++b) {
    const std::string id = std::to_string(b);
    root.children.push_back(NodeSpec{"ReactiveSequence",
                                     "branch" + id,
                                     {},
                                     {NodeSpec{"Holds", "holds" + id, {}, {}},
                                      NodeSpec{"Timeout",
                                               "timeout" + id,
                                               {{"timeoutMs", "1e9"}},
                                               {NodeSpec{"Servo", "servo" + id, {}, {}}}}}});
  }
  NodeSpec fallback{"ReactiveFallback", "fallback", {}, {}};
  for (int f = 0; f < failing; ++f) {
    fallback.children.push_back(NodeSpec{"Never", "never" + std::to_string(f), {}, {}});
  }
  fallback.children.push_back(NodeSpec{"Servo", "servoLast", {}, {}});
  root.children.push_back(std::move(fallback));
  return root;
}

void tickTree(benchmark::State& state, int branches, int failing, bool observe) {
  const NodeRegistry registry = makeRegistry();
  CopyingObserver observer;
  VirtualClock clock;
  Tree tree = registry.build(makeTree(branches, failing), {&clock, observe ? &observer : nullptr});
  for (auto _ : state) {
    clock.advance(std::chrono::milliseconds(1));
    benchmark::DoNotOptimize(tree.tick());
  }
  state.counters["nodes"] = static_cast<double>(tree.nodes().size());
  state.counters["ticks/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  if (observe) {
    state.counters["records/tick"] =
        static_cast<double>(observer.total()) / static_cast<double>(state.iterations());
  }
}

void BM_Tick20(benchmark::State& s) { tickTree(s, 4, 1, false); }
void BM_Tick20Observed(benchmark::State& s) { tickTree(s, 4, 1, true); }
void BM_Tick50(benchmark::State& s) { tickTree(s, 11, 3, false); }
void BM_Tick50Observed(benchmark::State& s) { tickTree(s, 11, 3, true); }

BENCHMARK(BM_Tick20);
BENCHMARK(BM_Tick20Observed);
BENCHMARK(BM_Tick50);
BENCHMARK(BM_Tick50Observed);

}  // namespace

BENCHMARK_MAIN();
