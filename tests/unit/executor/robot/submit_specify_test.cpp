// SPDX-License-Identifier: MIT
// The task service's submit-time specifier and the executor's TaskEnvironment seam, with a
// scripted specifier and a recording environment (no simulator).
#include <gtest/gtest.h>

#include <filesystem>

#include "executor/task_service.h"

namespace rkg::executor {
namespace {

namespace fs = std::filesystem;

struct ServiceRig : ::testing::Test {
  ServiceRig() {
    dir = fs::temp_directory_path() / ("rkg_submit_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    store = std::make_unique<storage::QuadStore>((dir / "t.db").string());
    writer = std::make_unique<StoreEventWriter>(*store, StoreEventWriter::Mode::PerTick);
    ExecutorOptions o;
    o.virtualClock = &clock;
    executor = std::make_unique<Executor>(*store, bt::NodeRegistry::withBuiltins(), *writer, o);
    service = std::make_unique<TaskService>(*store, *executor);
  }
  ~ServiceRig() override {
    service.reset();
    executor.reset();
    writer.reset();
    store.reset();
    fs::remove_all(dir);
  }
  std::uint64_t quads() const { return store->read().count({}); }

  fs::path dir;
  bt::VirtualClock clock;
  std::unique_ptr<storage::QuadStore> store;
  std::unique_ptr<StoreEventWriter> writer;
  std::unique_ptr<Executor> executor;
  std::unique_ptr<TaskService> service;
};

TEST_F(ServiceRig, ContextOnlySubmissionIsSpecifiedAndExplained) {
  service->setSpecifier([](task::TaskDescription& t, const storage::Snapshot&) {
    SubmitSpecification s;
    if (t.contextLabel != "grasp the pen") {
      s.reason = "nothing like it";
      return s;
    }
    s.found = true;
    t.tree = bt::NodeSpec{"Sequence", "root", {}, {bt::NodeSpec{"AlwaysSuccess", "ok", {}, {}}}};
    s.json = R"({"experience": "exp_1"})";
    s.triples.addLiteral(t.iri + "_specification", "https://w3id.org/rkg/kb#context",
                         t.contextLabel);
    return s;
  });
  const std::uint64_t before = quads();
  try {
    service->submitJson(R"({"context": "juggle"})");
    FAIL() << "no error";
  } catch (const TaskError& e) {
    EXPECT_EQ(e.kind(), TaskErrorKind::Invalid);
    EXPECT_NE(std::string(e.what()).find("nothing like it"), std::string::npos) << e.what();
  }
  EXPECT_EQ(quads(), before);  // nothing half-stored
  EXPECT_THROW(service->submitJson(R"({"id": "x"})"),
               TaskError);  // neither tree nor context

  const TaskSummary s = service->submitJson(R"({"id": "p", "context": "grasp the pen"})");
  EXPECT_NE(s.toJson().find(R"("specification":{"experience":"exp_1"})"), std::string::npos)
      << s.toJson();
  // Stored with its tree and the explanation in the task graph; it runs.
  const storage::Snapshot snap = store->read();
  const auto g = snap.lookup(storage::Term::iri("https://w3id.org/rkg/graph/task/p"));
  ASSERT_TRUE(g);
  const auto p = snap.lookup(storage::Term::iri("https://w3id.org/rkg/kb#context"));
  ASSERT_TRUE(p);
  EXPECT_EQ(snap.count({.p = *p, .g = *g}), 1u);
  EXPECT_TRUE(executor->runNext());
  EXPECT_EQ(service->get("p").state, task::TaskState::Succeeded);
}

/// Records the executor's calls.
struct Recorder final : TaskEnvironment {
  void beginTask(const task::TaskDescription& t) override { calls.push_back("begin " + t.id()); }
  void advance(std::chrono::nanoseconds period) override {
    calls.push_back("advance " + std::to_string(period.count() / 1000000));
  }
  void endTask(const task::TaskDescription&, bool ok) override {
    calls.push_back(ok ? "end ok" : "end failed");
  }
  std::vector<std::string> calls;
};

TEST_F(ServiceRig, EnvironmentAdvancesOncePerTickPeriod) {
  Recorder env;
  executor->setEnvironment(&env);
  service->submitJson(R"({"id": "r", "tickRate": 4, "tree": {"type": "Repeat",
    "params": {"numCycles": 3}, "children": [{"type": "AlwaysSuccess"}]}})");
  // Repeat of an action that succeeds at once completes in one tick: make it take ticks.
  EXPECT_TRUE(executor->runNext());
  ASSERT_GE(env.calls.size(), 2u);
  EXPECT_EQ(env.calls.front(), "begin r");
  EXPECT_EQ(env.calls.back(), "end ok");
  const std::uint64_t ticks = service->get("r").ticks;
  // One advance between consecutive ticks, each one period (250 ms) long.
  EXPECT_EQ(env.calls.size(), ticks + 1);
  for (std::size_t i = 1; i + 1 < env.calls.size(); ++i) EXPECT_EQ(env.calls[i], "advance 250");
}

}  // namespace
}  // namespace rkg::executor
