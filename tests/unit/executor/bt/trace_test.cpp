// SPDX-License-Identifier: MIT
// The tick trace: record fields, and the routing relations the conceptualizer turns into
// kgs:nextEvent (sequence; fallback from a failed child) and kgs:hasConcurrentEvent (parallel).
#include "tests/unit/executor/bt/bt_test_support.h"

#include <utility>

namespace rkg::executor::bt::test {
namespace {

using TraceTest = BtTest;

/// The pairs (from, to) of node names that a conceptualizer would link by kgs:nextEvent.
std::vector<std::pair<std::string, std::string>> nextEvents(const TickTrace& trace) {
  std::vector<std::pair<std::string, std::string>> out;
  for (RecordIndex i = 0; i < trace.records().size(); ++i) {
    const RecordIndex next = trace.routedNext(i);
    if (next != kNoRecord) out.emplace_back(trace[i].node->name(), trace[next].node->name());
  }
  return out;
}

/// The pairs (parallel, child) a conceptualizer would link by kgs:hasConcurrentEvent.
std::vector<std::pair<std::string, std::string>> concurrentEvents(const TickTrace& trace) {
  std::vector<std::pair<std::string, std::string>> out;
  for (RecordIndex i = 0; i < trace.records().size(); ++i) {
    const RecordIndex parent = trace.concurrentParent(i);
    if (parent != kNoRecord) out.emplace_back(trace[parent].node->name(), trace[i].node->name());
  }
  return out;
}

using Pairs = std::vector<std::pair<std::string, std::string>>;

TEST_F(TraceTest, RecordsCarryNodeParentChildIndexStatusAndTick) {
  Tree t =
      build(N("Sequence", "seq", {A("a", "S"), N("Inverter", "inv", {A("b", "F")}), A("c", "R")}));
  clock.advance(std::chrono::seconds(5));
  t.tick();
  ASSERT_TRUE(observer.last.has_value());
  const TickTrace& first = *observer.last;
  EXPECT_EQ(first.tickIndex(), 0u);
  EXPECT_EQ(first.time(), Clock::TimePoint{std::chrono::seconds(5)});
  EXPECT_FALSE(first.isCancellation());
  EXPECT_EQ(first.toString(), "seq=R{a=S > inv=S{b=F} > c=R}");
  ASSERT_EQ(first.records().size(), 5u);

  const TickRecord& seq = first[0];
  EXPECT_EQ(seq.node->name(), "seq");
  EXPECT_EQ(seq.node->type(), "Sequence");
  EXPECT_EQ(seq.nodeId, 0u);
  EXPECT_EQ(seq.parentId, kNoNode);
  EXPECT_EQ(seq.parent, kNoRecord);
  EXPECT_EQ(seq.kind, NodeKind::Control);
  EXPECT_EQ(seq.routing, Routing::Sequential);
  EXPECT_EQ(seq.status, Status::Running);
  EXPECT_EQ(seq.firstChild, 1u);
  EXPECT_EQ(seq.lastChild, 4u);
  EXPECT_EQ(seq.childCount, 3u);
  EXPECT_EQ(seq.tick, 0u);

  const TickRecord& inv = first[2];
  EXPECT_EQ(inv.node->name(), "inv");
  EXPECT_EQ(inv.node->type(), "Inverter");
  EXPECT_EQ(inv.nodeId, 2u);
  EXPECT_EQ(inv.parentId, 0u);
  EXPECT_EQ(inv.parent, 0u);
  EXPECT_EQ(inv.childIndex, 1u);
  EXPECT_EQ(inv.kind, NodeKind::Decorator);
  EXPECT_EQ(inv.routing, Routing::Single);
  EXPECT_EQ(inv.status, Status::Success);
  EXPECT_EQ(inv.nextSibling, 4u);

  const TickRecord& b = first[3];
  EXPECT_EQ(b.node->name(), "b");
  EXPECT_EQ(b.nodeId, 3u);
  EXPECT_EQ(b.parentId, 2u);
  EXPECT_EQ(b.parent, 2u);
  EXPECT_EQ(b.childIndex, 0u);
  EXPECT_EQ(b.kind, NodeKind::Action);
  EXPECT_EQ(b.routing, Routing::None);
  EXPECT_EQ(b.status, Status::Failure);
  EXPECT_EQ(b.nextSibling, kNoRecord);
  EXPECT_EQ(first.routedNext(3), kNoRecord);  // a decorator's child has no successor

  const TickRecord& c = first[4];
  EXPECT_EQ(c.nodeId, 4u);
  EXPECT_EQ(c.childIndex, 2u);
  EXPECT_EQ(c.status, Status::Running);

  clock.advance(std::chrono::seconds(1));
  t.tick();  // the sequence resumes at c
  const TickTrace& second = *observer.last;
  EXPECT_EQ(second.tickIndex(), 1u);
  EXPECT_EQ(second.time(), Clock::TimePoint{std::chrono::seconds(6)});
  EXPECT_EQ(second.toString(), "seq=R{c=R}");
  EXPECT_EQ(second[1].childIndex, 2u);
  EXPECT_EQ(second[1].tick, 1u);
}

TEST_F(TraceTest, SequenceRoutesFromEachChildToTheNext) {
  Tree t = build(N("Sequence", "seq", {A("a", "S"), A("b", "S"), A("c", "F"), A("d", "S")}));
  t.tick();
  const TickTrace& tr = *observer.last;
  EXPECT_EQ(nextEvents(tr), (Pairs{{"a", "b"}, {"b", "c"}}));
  EXPECT_TRUE(concurrentEvents(tr).empty());
}

TEST_F(TraceTest, FallbackRoutesOnlyFromFailedChildren) {
  Tree t = build(N("Fallback", "fb", {A("a", "F"), A("b", "F"), A("c", "S"), A("d", "S")}));
  t.tick();
  const TickTrace& tr = *observer.last;
  EXPECT_EQ(nextEvents(tr), (Pairs{{"a", "b"}, {"b", "c"}}));
  for (RecordIndex i = 0; i < tr.records().size(); ++i) {
    if (tr.routedNext(i) != kNoRecord) {
      EXPECT_EQ(tr[i].status, Status::Failure);
    }
  }
}

TEST_F(TraceTest, ParallelLinksItsChildrenConcurrentlyAndNotSequentially) {
  Tree t = build(N("Parallel", "par", {A("a", "R"), A("b", "S"), A("c", "R")}));
  t.tick();
  const TickTrace& tr = *observer.last;
  EXPECT_EQ(concurrentEvents(tr), (Pairs{{"par", "a"}, {"par", "b"}, {"par", "c"}}));
  EXPECT_TRUE(nextEvents(tr).empty());
  EXPECT_EQ(tr[0].routing, Routing::Concurrent);
  // The next tick only ticks the children still running.
  t.tick();
  EXPECT_EQ(concurrentEvents(*observer.last), (Pairs{{"par", "a"}, {"par", "c"}}));
}

TEST_F(TraceTest, ConstraintsInParallelInsideASequence) {
  // The paper's shape: sequence of (approach, parallel of two constraints, grasp).
  Tree t = build(N("Sequence", "task",
                   {A("approach", "S"), N("Parallel", "align", {A("p2p", "RS"), A("par", "RRS")}),
                    A("grasp", "S")}));
  t.tick();
  EXPECT_EQ(observer.ticks.back(), "task=R{approach=S > align=R{p2p=R | par=R}}");
  EXPECT_EQ(nextEvents(*observer.last), (Pairs{{"approach", "align"}}));
  EXPECT_EQ(concurrentEvents(*observer.last), (Pairs{{"align", "p2p"}, {"align", "par"}}));
  t.tick();
  EXPECT_EQ(observer.ticks.back(), "task=R{align=R{p2p=S | par=R}}");
  t.tick();
  EXPECT_EQ(observer.ticks.back(), "task=S{align=S{par=S} > grasp=S}");
  EXPECT_EQ(nextEvents(*observer.last), (Pairs{{"align", "grasp"}}));
  EXPECT_EQ(concurrentEvents(*observer.last), (Pairs{{"align", "par"}}));
}

TEST_F(TraceTest, HaltsNameTheRecordThatCausedThem) {
  Tree t = build(N("ReactiveSequence", "seq", {C("ok", "ok"), A("work", "R")}));
  t.blackboard().set("ok", true);
  t.tick();
  t.blackboard().set("ok", false);
  t.tick();
  const TickTrace& tr = *observer.last;
  ASSERT_EQ(tr.halts().size(), 1u);
  EXPECT_EQ(tr.halts()[0].node->name(), "work");
  EXPECT_EQ(tr.halts()[0].nodeId, 2u);
  EXPECT_EQ(tr.halts()[0].by, 0u);  // the sequence's record
}

TEST_F(TraceTest, CancellationIsReportedThroughOnHalt) {
  Tree t = build(N("Sequence", "seq", {A("a", "R")}));
  t.tick();
  t.tick();
  std::size_t ticksBefore = observer.ticks.size();
  t.halt();
  EXPECT_EQ(observer.ticks.size(), ticksBefore);
  ASSERT_EQ(observer.cancels.size(), 1u);
  EXPECT_EQ(observer.cancels[0], "halted[a, seq]");
}

TEST_F(TraceTest, EveryNodeIsTickedAtMostOncePerRootTick) {
  // Retry and Repeat re-run their child on the next tick, never within one.
  Tree t = build(N("Sequence", "seq",
                   {N("Retry", "retry", {A("a", "F|F|S")}, {{"numAttempts", "5"}}),
                    N("Repeat", "rep", {A("b", "S")}, {{"numCycles", "3"}}),
                    N("Parallel", "par", {A("c", "S"), A("d", "RS")})}));
  for (int i = 0; i < 12; ++i) {
    t.tick();
    std::vector<int> seen(t.nodes().size(), 0);
    for (const TickRecord& r : observer.last->records()) EXPECT_EQ(++seen[r.nodeId], 1);
  }
}

TEST_F(TraceTest, NoObserverMeansNoTraceButTheSameBehaviour) {
  Tree t = registry.build(N("Sequence", "seq", {A("a", "S"), A("b", "RS")}), {&clock, nullptr});
  EXPECT_EQ(run(t, 2), "RS");
  EXPECT_TRUE(observer.ticks.empty());
  PrintingObserver late;
  t.setObserver(&late);
  t.tick();
  EXPECT_EQ(late.ticks.back(), "seq=R{a=S > b=R}");
  EXPECT_EQ(late.last->tickIndex(), 2u);
}

TEST_F(TraceTest, ALeafExceptionIsMarkedInTheTrace) {
  registry.addAction("Boom", [](TickContext&, const NodeParams&) -> Status {
    throw std::runtime_error("gripper fault");
  });
  Tree t = build(N("Fallback", "fb", {N("Boom", "boom"), A("b", "S")}));
  EXPECT_EQ(run(t, 1), "S");
  EXPECT_EQ(observer.ticks.back(), "fb=S{boom=F! > b=S}");
  EXPECT_TRUE(observer.last->records()[1].threw);
  EXPECT_EQ(t.find("boom")->lastError(), "gripper fault");
}

}  // namespace
}  // namespace rkg::executor::bt::test
