// SPDX-License-Identifier: MIT
// Throughput of ticking with conceptualization on (a measurement, not a timed assertion):
// disabled by default; run with --gtest_also_run_disabled_tests. RKG_BENCH_SECONDS sets the
// duration of the real-time run (default 5). The fuller benchmark, with SPARQL clients and the
// writer's CPU by phase, is tests/bench/executor (rkg_executor_bench).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "core_test_support.h"

namespace rkg::executor::testing {
namespace {

/// A sequence of leaves, each Running for 20 ticks: each tick ticks the root and one leaf.
std::string longSequence(int leaves) {
  std::string children;
  for (int i = 0; i < leaves; ++i)
    children += std::string(i ? "," : "") + R"({"type": "Sim", "name": "n)" + std::to_string(i) +
                R"(", "params": {"running": 20}})";
  return R"({"type": "Repeat", "name": "loop", "params": {"numCycles": -1}, "children": [
            {"type": "Sequence", "name": "root", "children": [)" +
         children + "]}]}";
}

/// A parallel node over leaves that keep running: each tick ticks every node.
std::string wideTree(int leaves) {
  std::string children;
  for (int i = 0; i < leaves; ++i)
    children += std::string(i ? "," : "") + R"({"type": "Sim", "name": "n)" + std::to_string(i) +
                R"(", "params": {"running": 1000000000}})";
  return R"({"type": "Parallel", "name": "root", "children": [)" + children + "]}";
}

void measure(bool realTime, bool every, int nodes, double seconds, int readers) {
  TempStore store;
  bt::VirtualClock clock;
  StoreEventWriter writer(*store);
  ExecutorOptions options;
  if (!realTime) options.virtualClock = &clock;
  options.maxTicksPerTask = static_cast<std::uint64_t>(seconds * 1000);
  std::vector<std::uint32_t> tickMicros;
  tickMicros.reserve(options.maxTicksPerTask);
  options.tickTimer = [&](std::chrono::nanoseconds d) {
    tickMicros.push_back(static_cast<std::uint32_t>(d.count() / 1000));
  };
  Executor executor(*store, simRegistry(), writer, options);
  TaskService service(*store, executor);
  service.submitJson(R"({"id": "bench", "actor": "robot_1", "place": "table", "tickRate": 1000,
                         "tree": )" +
                     (every ? wideTree(nodes - 1) : longSequence(nodes - 2)) + "}");
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> queries{0};
  std::vector<std::thread> clients;
  for (int i = 0; i < readers; ++i) {
    clients.emplace_back([&] {
      while (!done) {
        auto snap = store->read();
        auto g = snap.lookup(storage::Term::iri(kVocab.historyGraph("bench")));
        auto p = snap.lookup(storage::Term::iri(kVocab.kgs("hasStatus")));
        // The latest status of a node: a short range scan, as a SPARQL client polling would.
        if (g && p) snap.count({.p = *p, .g = *g}, 200);
        ++queries;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    });
  }
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(executor.runNext());
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  done = true;
  for (auto& c : clients) c.join();
  const WriterStats s = writer.stats();
  LatencyHistogram ticks;
  for (std::uint32_t t : tickMicros) ticks.add(t);
  std::printf(
      "[%s] %d-node tree, %s, %llu ticks in %.2f s: %.0f ticks/s, %.0f commits/s, %.0f quads/s, "
      "tick-to-commit p50 %.2f ms p99 %.2f ms max %.2f ms; tick (with conceptualization) p99 "
      "%.3f ms; %d readers made %llu queries\n",
      realTime ? "1 kHz real time" : "virtual time, as fast as possible", nodes,
      every ? "every node ticked" : "one leaf running at a time",
      static_cast<unsigned long long>(s.batches), elapsed, s.batches / elapsed, s.commits / elapsed,
      s.quads / elapsed, s.latencyQuantile(0.5) / 1000, s.latencyQuantile(0.99) / 1000,
      s.latencyQuantile(1.0) / 1000, ticks.quantile(0.99) / 1000, readers,
      static_cast<unsigned long long>(queries.load()));
  EXPECT_EQ(s.batches, options.maxTicksPerTask);
}

double benchSeconds() {
  const char* env = std::getenv("RKG_BENCH_SECONDS");
  return env ? std::atof(env) : 5.0;
}

TEST(Throughput, DISABLED_RealTime1kHz50NodesSequence) {
  measure(true, false, 50, benchSeconds(), 4);
}
TEST(Throughput, DISABLED_RealTime1kHz50NodesAllTicked) {
  measure(true, true, 50, benchSeconds(), 4);
}
TEST(Throughput, DISABLED_RealTime1kHz10NodesAllTicked) {
  measure(true, true, 10, benchSeconds(), 4);
}
TEST(Throughput, DISABLED_VirtualTime50NodesSequence) {
  measure(false, false, 50, benchSeconds(), 0);
}
TEST(Throughput, DISABLED_VirtualTime50NodesAllTicked) {
  measure(false, true, 50, benchSeconds(), 0);
}

}  // namespace
}  // namespace rkg::executor::testing
