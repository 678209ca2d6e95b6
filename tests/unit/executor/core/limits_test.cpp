// SPDX-License-Identifier: MIT
// Issue 20 for tasks: tree limits checked before anything is stored, a stored task past them
// (an older version's) failing at load time without a crash or a retry, parameters checked by
// type and range from the registry, scene names confined to the scenes folder.
#include <gtest/gtest.h>

#include "core_test_support.h"
#include "executor/task/json_task.h"

namespace rkg::executor::testing {
namespace {

/// A JSON tree of `depth` nested Inverters around one AlwaysSuccess leaf.
std::string nestedInverters(std::size_t depth) {
  std::string out;
  for (std::size_t i = 0; i < depth; ++i) out += R"({"type": "Inverter", "children": [)";
  out += R"({"type": "AlwaysSuccess"})";
  for (std::size_t i = 0; i < depth; ++i) out += "]}";
  return out;
}

/// A Sequence of `leaves` AlwaysSuccess children (leaves + 1 nodes).
std::string flatTree(std::size_t leaves) {
  std::string out = R"({"type": "Sequence", "children": [)";
  for (std::size_t i = 0; i < leaves; ++i)
    out += std::string(i ? "," : "") + R"({"type": "AlwaysSuccess"})";
  return out + "]}";
}

std::string submitError(Rig& rig, const std::string& body) {
  try {
    rig.service->submitJson(body);
  } catch (const TaskError& e) {
    EXPECT_EQ(e.kind(), TaskErrorKind::Invalid) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << body.substr(0, 200);
  return {};
}

std::size_t namedGraphCount(storage::QuadStore& store) { return store.read().namedGraphs().size(); }

TEST(TaskLimits, TenThousandNestedInvertersAreRefusedBeforeAnythingIsStored) {
  Rig rig;
  const std::string message =
      submitError(rig, R"({"id": "deep", "tree": )" + nestedInverters(10000) + "}");
  EXPECT_NE(message.find("max-tree-depth 64"), std::string::npos) << message;
  EXPECT_EQ(namedGraphCount(*rig.store), 0u);
  EXPECT_FALSE(rig.executor->runNext());
  // The limit is the depth: 64 levels (63 Inverters and the leaf) are accepted and run.
  EXPECT_EQ(rig.service->submitJson(R"({"id": "ok", "tree": )" + nestedInverters(63) + "}").id,
            "ok");
  EXPECT_NE(submitError(rig, R"({"id": "over", "tree": )" + nestedInverters(64) + "}")
                .find("max-tree-depth 64"),
            std::string::npos);
  EXPECT_TRUE(rig.executor->runNext());
  EXPECT_EQ(rig.service->get("ok").state, task::TaskState::Failed);  // 63 inversions of Success
  EXPECT_EQ(rig.service->get("ok").message, "the root node returned Failure");
}

TEST(TaskLimits, DeeplyNestedJsonIsRefusedWhileParsing) {
  Rig rig;
  // A million nested arrays: refused at the first value too deep, not parsed in full.
  const std::string deep = R"({"id": "arr", "tree": {"type": "AlwaysSuccess", "params": {"x": )" +
                           std::string(1000000, '[') + std::string(1000000, ']') + "}}}";
  const std::string message = submitError(rig, deep);
  EXPECT_NE(message.find("max-tree-depth 64"), std::string::npos) << message;
  EXPECT_EQ(namedGraphCount(*rig.store), 0u);
}

TEST(TaskLimits, NodeCountIsLimitedAndConfigurable) {
  Rig rig;
  EXPECT_NE(submitError(rig, R"({"tree": )" + flatTree(10000) + "}").find("max-tree-nodes 10000"),
            std::string::npos);
  EXPECT_EQ(rig.service->submitJson(R"({"id": "big", "tree": )" + flatTree(9999) + "}").id, "big");
  rig.executor->registry().setLimits({.maxDepth = 3, .maxNodes = 4});
  EXPECT_NE(submitError(rig, R"({"tree": )" + flatTree(4) + "}").find("max-tree-nodes 4"),
            std::string::npos);
  EXPECT_NE(submitError(rig, R"({"tree": )" + nestedInverters(3) + "}").find("max-tree-depth 3"),
            std::string::npos);
  EXPECT_NO_THROW(rig.service->submitJson(R"({"tree": )" + nestedInverters(2) + "}"));
}

TEST(TaskLimits, TurtleTaskGraphsPastTheLimitsAreRefused) {
  Rig rig;
  std::string ttl =
      "@prefix kgs: <https://w3id.org/rkg/kgs#> . @prefix kgr: "
      "<https://w3id.org/rkg/kgr#> . @prefix revt: <https://w3id.org/rkg/revt#> .\n"
      "kgr:chain a kgs:Task ; kgs:hasRootNode revt:n0 .\n";
  for (int i = 0; i < 10000; ++i)
    ttl += "revt:n" + std::to_string(i) + " a kgs:InverterNodeEvent ; kgs:hasChild revt:n" +
           std::to_string(i + 1) + " .\nrevt:n" + std::to_string(i + 1) + " kgs:childIndex 0 .\n";
  ttl += "revt:n10000 a kgs:ActionNodeEvent ; kgs:nodeType \"AlwaysSuccess\" .\n";
  try {
    rig.service->submitRdf(ttl, storage::RdfSyntax::Turtle);
    ADD_FAILURE() << "accepted";
  } catch (const TaskError& e) {
    EXPECT_EQ(e.kind(), TaskErrorKind::Invalid);
    EXPECT_NE(std::string(e.what()).find("max-tree-depth 64"), std::string::npos) << e.what();
  }
  EXPECT_EQ(namedGraphCount(*rig.store), 0u);
}

/// Writes a task graph straight into the store, as a version without limits (or a SPARQL
/// update) could have: a queued task whose tree is a chain of `depth` Inverters.
void storeDeepTask(storage::QuadStore& store, const std::string& id, std::size_t depth) {
  task::TaskDescription t;
  t.iri = kVocab.taskIri(id);
  t.state = kVocab.state(task::TaskState::Queued);
  task::TripleSet triples;
  triples.addIri(t.iri, task::Vocabulary::rdf("type"), kVocab.kgs("Task"));
  triples.addIri(t.iri, kVocab.kgs("hasTaskState"), t.state);
  triples.addIri(t.iri, kVocab.kgs("hasRootNode"), kVocab.revt(id + "_n0"));
  for (std::size_t i = 0; i < depth; ++i) {
    const std::string n = kVocab.revt(id + "_n" + std::to_string(i));
    const std::string c = kVocab.revt(id + "_n" + std::to_string(i + 1));
    triples.addIri(n, task::Vocabulary::rdf("type"), kVocab.kgs("InverterNodeEvent"));
    triples.addIri(n, kVocab.kgs("hasChild"), c);
    triples.addLiteral(c, kVocab.kgs("childIndex"), "0", task::Vocabulary::xsd("integer"));
  }
  triples.addLiteral(kVocab.revt(id + "_n" + std::to_string(depth)), kVocab.kgs("nodeType"),
                     "AlwaysSuccess");
  auto txn = store.write();
  const storage::TermId g = txn.intern(storage::Term::iri(kVocab.taskGraph(id)));
  txn.createGraph(g);
  for (const task::Triple& tr : triples.triples())
    txn.insert({txn.intern(tr.s), txn.intern(tr.p), txn.intern(tr.o), g});
  txn.commit();
}

TEST(TaskLimits, AStoredTaskPastTheLimitsFailsAtLoadTimeAndIsNotRetried) {
  Rig rig;
  storeDeepTask(*rig.store, "old", 10000);
  rig.service->submitJson(R"({"id": "after", "tree": {"type": "AlwaysSuccess"}})");
  // Pulled first (the oldest), it fails with its reason instead of crashing the executor.
  ASSERT_TRUE(rig.executor->runNext());
  const TaskSummary old = rig.service->get("old");
  EXPECT_EQ(old.state, task::TaskState::Failed);
  EXPECT_NE(old.message.find("max-tree-depth 64"), std::string::npos) << old.message;
  // The next task runs; the failed one is never pulled again.
  ASSERT_TRUE(rig.executor->runNext());
  EXPECT_EQ(rig.service->get("after").state, task::TaskState::Succeeded);
  EXPECT_FALSE(rig.executor->runNext());
  // And after a restart of the executor thread it stays Failed.
  rig.executor->start();
  rig.executor->stop();
  EXPECT_EQ(rig.service->get("old").state, task::TaskState::Failed);
}

TEST(TaskParams, ValuesAreCheckedByTypeAndRangeFromTheRegistry) {
  Rig rig;
  auto sleep = [](const std::string& value) {
    return R"({"tree": {"type": "Sleep", "name": "nap", "params": {"sleepMs": )" + value + "}}}";
  };
  // Out of range for a double: a 400 naming the problem (was a 500).
  EXPECT_NE(submitError(rig, sleep("1e400")).find("not JSON"), std::string::npos);
  // A string where the registry declares a number.
  std::string m = submitError(rig, sleep(R"("10")"));
  EXPECT_NE(m.find("$.tree.params.sleepMs: must be a number"), std::string::npos) << m;
  m = submitError(rig, sleep("0"));
  EXPECT_NE(m.find("parameter 'sleepMs' must be > 0"), std::string::npos) << m;
  m = submitError(rig, sleep("-5"));
  EXPECT_NE(m.find("must be > 0"), std::string::npos) << m;
  m = submitError(rig, sleep("1e13"));
  EXPECT_NE(m.find("<= 9000000000000"), std::string::npos) << m;
  // Missing, unknown and mistyped parameters.
  m = submitError(rig, R"({"tree": {"type": "Sleep", "name": "nap"}})");
  EXPECT_NE(m.find("parameter 'sleepMs' is required"), std::string::npos) << m;
  m = submitError(rig, R"({"id": "u", "tree": {"type": "Sleep", "name": "nap",
                          "params": {"sleepMs": 5, "snooze": true}}})");
  EXPECT_EQ(m, kVocab.revt("u_nap") + ": unknown parameter \"snooze\" for node type Sleep");
  m = submitError(rig, R"({"tree": {"type": "Retry", "params": {"numAttempts": 2.5},
                          "children": [{"type": "AlwaysSuccess"}]}})");
  EXPECT_NE(m.find("must be an integer"), std::string::npos) << m;
  m = submitError(rig, R"({"tree": {"type": "Retry", "params": {"numAttempts": -2},
                          "children": [{"type": "AlwaysSuccess"}]}})");
  EXPECT_NE(m.find("must be >= -1"), std::string::npos) << m;
  EXPECT_EQ(namedGraphCount(*rig.store), 0u);
  // Good values are accepted.
  EXPECT_EQ(
      rig.service
          ->submitJson(R"({"id": "fine", "tree": {"type": "Sleep", "params": {"sleepMs": 10}}})")
          .id,
      "fine");
}

TEST(TaskParams, UnnamedNodesGetGeneratedNames) {
  // Names are optional (bt::NodeSpec::name): an unnamed node is "<type>_<pre-order index>".
  Rig rig;
  rig.service->submitJson(R"({"id": "anon", "tree": {"type": "Sequence", "children": [
                             {"type": "AlwaysSuccess"}, {"type": "Sim", "name": "s"}]}})");
  EXPECT_TRUE(rig.executor->runNext());
  EXPECT_EQ(rig.service->get("anon").state, task::TaskState::Succeeded);
  const auto types = pairs(*rig.store, kVocab.taskGraph("anon"), kVocab.kgs("nodeType"));
  EXPECT_EQ(types, (std::set<std::pair<std::string, std::string>>{
                       {node("anon", "Sequence_0"), "Sequence"},
                       {node("anon", "AlwaysSuccess_1"), "AlwaysSuccess"},
                       {node("anon", "s"), "Sim"}}));
}

TEST(TaskScenes, OnlyPlainNamesOfTheScenesFolder) {
  Rig rig;
  for (const char* scene : {"../../../../etc/passwd", "/etc/passwd", "scenes/marker_pen.json",
                            ".hidden", "a b.json", ""}) {
    const std::string m = submitError(
        rig, std::string(R"({"scene": ")") + scene + R"(", "tree": {"type": "AlwaysSuccess"}})");
    EXPECT_NE(m.find("$.scene"), std::string::npos) << scene << ": " << m;
  }
  EXPECT_NO_THROW(rig.service->submitJson(
      R"({"id": "pen", "scene": "marker_pen.json", "tree": {"type": "AlwaysSuccess"}})"));
  // The same rule for task graphs in RDF (kb:sceneFile).
  const std::string ttl = R"(
    @prefix kgs: <https://w3id.org/rkg/kgs#> . @prefix kgr: <https://w3id.org/rkg/kgr#> .
    @prefix kb: <https://w3id.org/rkg/kb#> .
    kgr:t a kgs:Task ; kb:initialFrame [ a kb:CameraFrame ; kb:sceneFile "../secret.json" ] .)";
  try {
    rig.service->submitRdf(ttl, storage::RdfSyntax::Turtle);
    ADD_FAILURE() << "accepted";
  } catch (const TaskError& e) {
    EXPECT_NE(std::string(e.what()).find("kb:sceneFile"), std::string::npos) << e.what();
  }
  EXPECT_EQ(namedGraphCount(*rig.store), 1u);
}

TEST(TaskErrors, OneHierarchy) {
  // Every error of the layer is an ExecutorError; only TaskError carries a kind.
  EXPECT_TRUE((std::is_base_of_v<ExecutorError, TaskError>));
  EXPECT_TRUE((std::is_base_of_v<ExecutorError, bt::BtError>));
  EXPECT_TRUE((std::is_base_of_v<bt::BuildError, bt::TreeLimitExceeded>));
  EXPECT_TRUE((std::is_base_of_v<ExecutorError, task::TaskGraphError>));
  EXPECT_EQ(TaskError(TaskErrorKind::NotFound, "x").kind(), TaskErrorKind::NotFound);
  EXPECT_EQ(toString(TaskErrorKind::Unavailable), "Unavailable");
  for (task::TaskState s :
       {task::TaskState::Queued, task::TaskState::Executing, task::TaskState::Succeeded,
        task::TaskState::Failed, task::TaskState::Cancelled})
    EXPECT_EQ(task::parseTaskState(task::toString(s)), s);
  EXPECT_FALSE(task::parseTaskState("Done"));
  EXPECT_TRUE(task::isFinal(task::TaskState::Cancelled));
  EXPECT_FALSE(task::isFinal(task::TaskState::Executing));
}

}  // namespace
}  // namespace rkg::executor::testing
