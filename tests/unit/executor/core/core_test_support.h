// SPDX-License-Identifier: MIT
// Fixtures for the executor tests: a temporary store, a simulated action, triple look-ups.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <set>
#include <string>

#include "executor/bt/registry.h"
#include "executor/executor.h"
#include "executor/task_service.h"
#include "storage/quad_store.h"

namespace rkg::executor::testing {

inline const task::Vocabulary kVocab;
inline constexpr std::int64_t kWallStart = 1700000000000;  // 2023-11-14T22:13:20.000Z

/// A simulated action: Running for `running` ticks of each run, then `result` (S or F).
class SimAction final : public bt::StatefulAction {
 public:
  SimAction(std::int64_t running, bool success) : running_(running), success_(success) {}
  bt::Status onStart(bt::TickContext&) override {
    left_ = running_;
    return step();
  }
  bt::Status onRunning(bt::TickContext&) override { return step(); }
  void onHalted(bt::TickContext&) override { ++halts; }
  int halts = 0;

 private:
  bt::Status step() {
    if (left_ > 0) {
      --left_;
      return bt::Status::Running;
    }
    return success_ ? bt::Status::Success : bt::Status::Failure;
  }
  std::int64_t running_, left_ = 0;
  bool success_;
};

inline bt::NodeRegistry simRegistry() {
  bt::NodeRegistry r = bt::NodeRegistry::withBuiltins();
  r.addStatefulAction(
      "Sim",
      [](const bt::NodeSpec& spec) {
        return std::make_unique<SimAction>(spec.params.getInt("running", 0),
                                           spec.params.getString("result", "S") != "F");
      },
      std::vector<std::string>{"running", "result"});
  return r;
}

/// A store in a fresh temporary file, removed afterwards.
class TempStore {
 public:
  TempStore() {
    static int n = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("rkg_core_test_" + std::to_string(::getpid()) + "_" + std::to_string(++n) + ".db");
    std::filesystem::remove(path_);
    store_ = std::make_unique<storage::QuadStore>(path_.string());
  }
  ~TempStore() {
    store_.reset();
    for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path_.string() + ext);
  }
  storage::QuadStore& operator*() { return *store_; }
  storage::QuadStore* operator->() { return store_.get(); }

 private:
  std::filesystem::path path_;
  std::unique_ptr<storage::QuadStore> store_;
};

/// The (s, o) pairs of predicate `p` in graph `g`, as IRIs/lexical forms.
inline std::set<std::pair<std::string, std::string>> pairs(storage::QuadStore& store,
                                                           const std::string& g,
                                                           const std::string& p) {
  std::set<std::pair<std::string, std::string>> out;
  auto snap = store.read();
  auto gid = snap.lookup(storage::Term::iri(g));
  auto pid = snap.lookup(storage::Term::iri(p));
  if (!gid || !pid) return out;
  storage::QuadPattern pattern;
  pattern.p = *pid;
  pattern.g = *gid;
  auto cursor = snap.scan(pattern);
  for (storage::Quad q; cursor.next(q);)
    out.emplace(snap.decode(q.s).value, snap.decode(q.o).value);
  return out;
}

inline bool graphExists(storage::QuadStore& store, const std::string& g) {
  auto snap = store.read();
  auto gid = snap.lookup(storage::Term::iri(g));
  return gid && snap.graphExists(*gid);
}

/// `revt:<task>_<name>_t<tick>`.
inline std::string inst(const std::string& task, const std::string& name, int tick) {
  return kVocab.revt(task + "_" + name + "_t" + std::to_string(tick));
}
inline std::string node(const std::string& task, const std::string& name) {
  return kVocab.revt(task + "_" + name);
}

/// An executor on a virtual clock with fixed wall time, writing through group commit.
struct Rig {
  explicit Rig(ExecutorOptions options = {}) {
    options.virtualClock = &clock;
    options.wallMillis = [] { return kWallStart; };
    writer = std::make_unique<StoreEventWriter>(*store);
    executor = std::make_unique<Executor>(*store, simRegistry(), *writer, std::move(options));
    service = std::make_unique<TaskService>(*store, *executor);
  }
  ~Rig() {
    executor->stop();
    service.reset();
    executor.reset();
    writer.reset();
  }
  std::string history(const std::string& id) const { return kVocab.historyGraph(id); }

  TempStore store;
  bt::VirtualClock clock;
  std::unique_ptr<StoreEventWriter> writer;
  std::unique_ptr<Executor> executor;
  std::unique_ptr<TaskService> service;
};

}  // namespace rkg::executor::testing
