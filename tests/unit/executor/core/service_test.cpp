// SPDX-License-Identifier: MIT
// The task service: typed errors with nothing half-stored, ids, Turtle/TriG submissions,
// summaries, subscriptions, and the specification hook.
#include "executor/task_service.h"

#include <gtest/gtest.h>

#include "core_test_support.h"

namespace rkg::executor::testing {
namespace {

using task::Vocabulary;

TaskErrorKind errorKind(const std::function<void()>& f, std::string* message = nullptr) {
  try {
    f();
  } catch (const TaskError& e) {
    if (message) *message = e.what();
    return e.kind();
  }
  ADD_FAILURE() << "no TaskError";
  return TaskErrorKind::Conflict;
}

std::size_t namedGraphCount(storage::QuadStore& store) { return store.read().namedGraphs().size(); }

TEST(TaskService, InvalidSubmissionsAre400AndStoreNothing) {
  Rig rig;
  std::string message;
  auto kind = errorKind(
      [&] {
        rig.service->submitJson(R"({"tree": {"type": "Sequence", "name": "root", "children": [
                                 {"type": "Teleport", "name": "beam"}]}})");
      },
      &message);
  EXPECT_EQ(kind, TaskErrorKind::Invalid);
  EXPECT_NE(message.find("Teleport"), std::string::npos) << message;
  EXPECT_EQ(message, kVocab.revt("task_1_beam") + ": unknown node type \"Teleport\"");
  EXPECT_EQ(
      errorKind(
          [&] {
            rig.service->submitJson(
                R"({"id": "p", "tree": {"type": "Sim", "name": "s", "params": {"speed": 1}}})");
          },
          &message),
      TaskErrorKind::Invalid);
  EXPECT_EQ(message, kVocab.revt("p_s") + ": unknown parameter \"speed\" for node type Sim");
  EXPECT_EQ(errorKind([&] {
              rig.service->submitJson(R"({"tree": {"type": "Retry", "name": "r",
                "params": {"numAttempts": "many"}, "children": [{"type": "AlwaysSuccess"}]}})");
            }),
            TaskErrorKind::Invalid);
  EXPECT_EQ(errorKind([&] { rig.service->submitJson("{not json"); }), TaskErrorKind::Invalid);
  EXPECT_EQ(
      errorKind([&] { rig.service->submitRdf("<a> <b> .", storage::RdfSyntax::Turtle); }, &message),
      TaskErrorKind::Invalid);
  EXPECT_TRUE(message.starts_with("line 1")) << message;
  EXPECT_EQ(errorKind([&] { rig.service->submit("x", "text/plain"); }), TaskErrorKind::Invalid);
  EXPECT_EQ(namedGraphCount(*rig.store), 0u);
  EXPECT_TRUE(rig.service->list().empty());
}

TEST(TaskService, AssignsIdsAndListsTasks) {
  Rig rig;
  auto a = rig.service->submitJson(R"({"context": "one", "tree": {"type": "AlwaysSuccess"}})");
  auto b = rig.service->submit(R"({"tree": {"type": "AlwaysSuccess"}})",
                               "application/json; charset=utf-8");
  EXPECT_EQ(a.id, "task_1");
  EXPECT_EQ(b.id, "task_2");
  EXPECT_EQ(a.state, task::TaskState::Queued);
  EXPECT_EQ(a.context, "one");
  EXPECT_EQ(TaskService::location(a.id), "/tasks/task_1");
  auto all = rig.service->list();
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].id, "task_1");
  EXPECT_EQ(all[1].id, "task_2");
  EXPECT_EQ(errorKind([&] { rig.service->submitJson(R"({"id": "task_1"})"); }),
            TaskErrorKind::Conflict);
  EXPECT_EQ(errorKind([&] { rig.service->get("task_9"); }), TaskErrorKind::NotFound);
  // A JSON body is what GET /tasks/{id} returns.
  EXPECT_NE(a.toJson().find(R"("state":"Queued")"), std::string::npos);
  // A new service over the same store continues the numbering.
  TaskService again(*rig.store, *rig.executor);
  EXPECT_EQ(again.submitJson(R"({"tree": {"type": "AlwaysSuccess"}})").id, "task_3");
}

constexpr std::string_view kTriG = R"(
@prefix kgs: <https://w3id.org/rkg/kgs#> . @prefix kgr: <https://w3id.org/rkg/kgr#> .
@prefix revt: <https://w3id.org/rkg/revt#> . @prefix owl: <http://www.w3.org/2002/07/owl#> .
@prefix dbr: <http://dbpedia.org/resource/> .
<urn:any-graph-name> {
  <http://example.org/tasks/task_9> a kgs:Task ; kgs:usesObject kgr:Apple_2 ; kgs:hasRootNode revt:Root_9 ;
      kgs:tickRate 100 ; kgs:hasTaskState kgs:Succeeded .
  kgr:Apple_2 a kgs:Object ; owl:sameAs dbr:Apple .
  revt:Root_9 a kgs:SequenceNodeEvent ; kgs:hasChild revt:Align_9 , revt:Grip_9 .
  revt:Align_9 kgs:nodeType "Sim" ; kgs:childIndex 0 ;
      kgs:hasParameter [ kgs:parameterName "running" ; kgs:parameterValue 2 ] .
  revt:Grip_9 kgs:nodeType "Sim" ; kgs:childIndex 1 .
}
)";

TEST(TaskService, RunsAHandWrittenTriGTaskGraph) {
  Rig rig;
  auto s = rig.service->submit(kTriG, "application/trig");
  EXPECT_EQ(s.id, "task_9");
  EXPECT_EQ(s.iri, "http://example.org/tasks/task_9");  // any IRI; its local name is the id
  EXPECT_EQ(s.state, task::TaskState::Queued);          // whatever the document said
  EXPECT_EQ(s.taskGraph, kVocab.taskGraph("task_9"));
  ASSERT_TRUE(rig.executor->runNext());
  s = rig.service->get("task_9");
  EXPECT_EQ(errorKind([&] { rig.service->cancel("task_9"); }), TaskErrorKind::Conflict);
  EXPECT_EQ(s.state, task::TaskState::Succeeded);
  EXPECT_EQ(s.ticks, 3u);
  EXPECT_EQ(s.events, 3u * 2 + 1);  // root+Align on ticks 0-1; root, Align, Grip on tick 2
  // The history uses the graph's own node IRIs.
  EXPECT_TRUE(pairs(*rig.store, rig.history("task_9"), kVocab.kgs("nextEvent"))
                  .count({kVocab.revt("Align_9_t2"), kVocab.revt("Grip_9_t2")}));
  EXPECT_FALSE(graphExists(*rig.store, "urn:any-graph-name"));
  std::string message;
  EXPECT_EQ(errorKind([&] { rig.service->submit(kTriG, "application/trig"); }, &message),
            TaskErrorKind::Conflict);
}

TEST(TaskService, SubscribersReceiveEvents) {
  Rig rig;
  auto s = rig.service->submitJson(
      R"({"tree": {"type": "Sequence", "name": "root", "children": [
           {"type": "Sim", "name": "a", "params": {"running": 2}}]}})");
  std::vector<std::string> seen;
  {
    auto sub =
        rig.service->subscribe(s.id, [&](const TaskEvent& e) { seen.push_back(e.toJson()); });
    ASSERT_TRUE(rig.executor->runNext());
  }
  ASSERT_EQ(seen.size(), 5u);
  EXPECT_EQ(seen[0], R"({"kind":"state","state":"Executing","task":"task_1"})");
  EXPECT_EQ(
      seen[1],
      R"({"currentNode":"a","kind":"tick","state":"Executing","status":"Running","task":"task_1","tick":0})");
  EXPECT_EQ(seen[4], R"({"kind":"state","state":"Succeeded","task":"task_1"})");
  // Unsubscribed: nothing more arrives.
  rig.service->submitJson(R"({"id": "other", "tree": {"type": "AlwaysSuccess"}})");
  ASSERT_TRUE(rig.executor->runNext());
  EXPECT_EQ(seen.size(), 5u);
  EXPECT_EQ(errorKind([&] { rig.service->subscribe("nope", [](const TaskEvent&) {}); }),
            TaskErrorKind::NotFound);
}

TEST(TaskService, QueuedSubscriptionsDropTicksButNeverStates) {
  Rig rig;
  rig.service->submitJson(R"({"id": "q", "tree": {"type": "Sim", "name": "a",
                              "params": {"running": 20}}})");
  auto queue = std::make_shared<TaskEventQueue>(4);
  auto sub = rig.service->subscribe("q", queue);
  ASSERT_TRUE(rig.executor->runNext());
  std::vector<TaskEvent> got;
  while (auto e = queue->pop(std::chrono::milliseconds(0))) got.push_back(*e);
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got.front().state, task::TaskState::Executing);
  EXPECT_EQ(got.back().state, task::TaskState::Succeeded);
  EXPECT_EQ(got[2].tick, 20u);  // the latest ticks are kept
  EXPECT_EQ(queue->dropped(), 21u - 2u);
  EXPECT_FALSE(queue->pop(std::chrono::milliseconds(1)));
}

TEST(TaskService, TasksWithoutATreeAreSpecifiedOrFail) {
  Rig rig;
  rig.service->submitJson(R"({"id": "open", "context": "apple to bowl"})");
  ASSERT_TRUE(rig.executor->runNext());
  auto s = rig.service->get("open");
  EXPECT_EQ(s.state, task::TaskState::Failed);
  EXPECT_EQ(s.message, "the task has no behaviour tree and none was specified");
  // With a specification hook (issue 7 will query the knowledge base), the task runs.
  rig.executor->setSpecifier([](task::TaskDescription& d, const storage::Snapshot&) {
    if (!d.tree) d.tree = bt::NodeSpec{"AlwaysSuccess", "done", {}, {}};
  });
  rig.service->submitJson(R"({"id": "specified", "context": "apple to bowl"})");
  ASSERT_TRUE(rig.executor->runNext());
  EXPECT_EQ(rig.service->get("specified").state, task::TaskState::Succeeded);
  EXPECT_EQ(rig.service->get("specified").ticks, 1u);
}

}  // namespace
}  // namespace rkg::executor::testing
