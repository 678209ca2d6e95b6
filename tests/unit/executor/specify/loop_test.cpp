// SPDX-License-Identifier: MIT
// Algorithm 1's loop, closed: a task run in the kinematic simulator succeeds, its abstracted
// experience is unioned into the knowledge base, and the next specification retrieves it.
#include <filesystem>
#include <memory>
#include <optional>

#include <gtest/gtest.h>
#include <unistd.h>

#include "executor/conceptualizer.h"
#include "executor/executor.h"
#include "executor/robot/robot_actions.h"
#include "executor/robot/robot_session.h"
#include "executor/specify/hook.h"
#include "executor/specify/specifier.h"
#include "executor/specify/wordnet.h"
#include "executor/task/json_task.h"
#include "executor/task/task_graph.h"

namespace rkg::executor::specify {
namespace {

namespace fs = std::filesystem;
const std::string kDbr = "http://dbpedia.org/resource/";

TEST(SpecifyLoop, ASucceededTaskIsTheNextSpecificationsExperience) {
  if (!fs::exists(defaultWordNetDir() + "/data.noun")) GTEST_SKIP() << "no WordNet database";
  const fs::path dir = fs::temp_directory_path() / ("rkg_loop_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    storage::QuadStore store((dir / "kb.db").string());
    ensureKnowledgeBase(store, RKG_SPECIFY_KB_DIR);
    const Specifier specifier;
    auto specify = [&](const std::string& context) {
      SpecifyRequest r;
      r.context = context;
      r.method = Method::Canonical;
      return specifier.specify(store.read(), r);
    };
    // Before: no experience grasped a lemon; WordNet climbs to the apple's.
    const Specification before = specify("grasp the lemon");
    ASSERT_TRUE(before.found);
    EXPECT_EQ(before.concepts.at(0).matched, kDbr + "Apple");

    // A lemon grasped in the kinematic simulator, as a task through the executor.
    // (Declared before the executor: its listener writes them until it is destroyed.)
    std::optional<task::TaskState> state;
    std::string message;
    robot::SessionOptions so;
    so.scenesDir = RKG_SPECIFY_SCENES_DIR;
    so.defaultScene = "lemon_bowl.json";
    so.driver = "kinematic";
    auto sessionOwner = std::make_unique<robot::RobotSession>(so);
    robot::RobotSession& session = *sessionOwner;
    bt::NodeRegistry registry = bt::NodeRegistry::withBuiltins();
    robot::registerRobotActions(registry, session);
    bt::VirtualClock clock;
    ExecutorOptions eo;
    eo.virtualClock = &clock;
    eo.maxTicksPerTask = 400;
    StoreEventWriter writer(store);
    Executor executor(store, std::move(registry), writer, eo);
    executor.setEnvironment(&session);
    const task::Vocabulary& v = executor.vocabulary();
    task::TaskDescription t = task::parseJsonTask(
        R"({"context": "grasp the lemon", "scene": "lemon_bowl.json", "combination": "sequential",
            "objects": [{"name": "lemon_1", "label": "lemon", "dbpedia": "Lemon"}],
            "tree": {"type": "Sequence", "children": [
              {"type": "Servo", "params": {"constraint": "p2p",
               "points": "gripper.grasp_point lemon.centroid", "targets": ["lemon_1"]}},
              {"type": "Approach", "params": {"object": "lemon"}},
              {"type": "Grasp"}, {"type": "Retreat"}]}})",
        v, "lemon_run");
    t.state = v.state(task::TaskState::Queued);
    {
      const task::TaskGraphCodec codec(v, &executor.registry());
      const task::TripleSet triples = codec.toRdf(t);
      auto txn = store.write();
      const storage::TermId g = txn.intern(storage::Term::iri(v.taskGraph("lemon_run")));
      txn.createGraph(g);
      for (const task::Triple& tr : triples.triples())
        txn.insert({txn.intern(tr.s), txn.intern(tr.p), txn.intern(tr.o), g});
      txn.commit();
    }
    executor.setListener([&](const TaskEvent& e) {
      if (e.kind == TaskEvent::Kind::State) state = e.state, message = e.message;
    });
    while (executor.runNext() && !(state && task::isFinal(*state))) {
    }
    ASSERT_EQ(state, task::TaskState::Succeeded) << message;
    EXPECT_EQ(session.heldObject(), "lemon");

    // After: the lemon's own experience, by its label, and the nearest for a lime.
    const std::string experience = t.iri;
    const Specification after = specify("grasp the lemon");
    ASSERT_TRUE(after.found);
    EXPECT_EQ(after.chosen, experience);
    EXPECT_EQ(after.concepts.at(0).via, "label");
    EXPECT_EQ(after.signature, "Sequential:p2p");
    const Specification lime = specify("pick up the lime");
    ASSERT_TRUE(lime.found);
    EXPECT_EQ(lime.chosen, experience) << lime.concepts.at(0).route;
    EXPECT_NE(lime.concepts.at(0).route.find("citrus"), std::string::npos);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rkg::executor::specify
