// SPDX-License-Identifier: MIT
// rkg_commit_bench: tick-sized writes through the WriterQueue at a fixed rate, with or without a
// commit observer that writes an outbox row per changed quad, and optional reader threads;
// reports tick-to-commit (posted -> durable) and reader latency percentiles. Storage only.
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "storage/quad_store.h"
#include "storage/writer_queue.h"
#ifndef RKG_NO_OBSERVERS
#include "storage/commit_observer.h"
#endif

using namespace rkg::storage;
using Clock = std::chrono::steady_clock;

namespace {

struct Args {
  double seconds = 10;
  int hz = 1000;  // 0: unpaced
  int quads = 21;
  int observers = 0;
  int readers = 0;
  int gatherUs = 0;
  int realtimePriority = 5;
  int staticQuads = 0;  // readers scan a predicate of this many quads that ticks never write
  std::string path = "/tmp/rkg-commit-bench.db";
};

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

#ifndef RKG_NO_OBSERVERS
/// What the fleet's outbox does: one row per changed quad, in the commit's transaction.
struct Outbox : CommitObserver {
  void onAttach(CommitContext& txn) override {
    txn.exec(
        "CREATE TABLE IF NOT EXISTS bench_outbox(seq INTEGER PRIMARY KEY, op INTEGER, s INTEGER, "
        "p INTEGER, o INTEGER, g INTEGER)");
  }
  void onCommit(CommitContext& txn, const Delta& d) override {
    auto& ins =
        txn.statement("INSERT INTO bench_outbox(op, s, p, o, g) VALUES(?1, ?2, ?3, ?4, ?5)");
    auto row = [&](int op, const Quad& q) {
      ins.bind(1, std::int64_t{op})
          .bind(2, static_cast<std::int64_t>(q.s))
          .bind(3, static_cast<std::int64_t>(q.p))
          .bind(4, static_cast<std::int64_t>(q.o))
          .bind(5, static_cast<std::int64_t>(q.g));
      ins.run();
    };
    for (const Quad& q : d.added) row(1, q);
    for (const Quad& q : d.removed) row(2, q);
  }
};
#endif

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    std::string k = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (k == "--seconds")
      a.seconds = std::stod(next());
    else if (k == "--hz")
      a.hz = std::stoi(next());
    else if (k == "--quads")
      a.quads = std::stoi(next());
    else if (k == "--observers")
      a.observers = std::stoi(next());
    else if (k == "--readers")
      a.readers = std::stoi(next());
    else if (k == "--gather-us")
      a.gatherUs = std::stoi(next());
    else if (k == "--db")
      a.path = next();
    else if (k == "--realtime-priority")
      a.realtimePriority = std::stoi(next());
    else if (k == "--static-reads")
      a.staticQuads = std::stoi(next());
    else {
      std::printf(
          "usage: rkg_commit_bench [--seconds S] [--hz N (0: unpaced)] [--quads N] "
          "[--observers 0|1] [--readers N (SCHED_IDLE)] [--gather-us N] [--realtime-priority N "
          "(writer, default 5)] [--static-reads N (readers scan an unwritten predicate of N "
          "quads)] "
          "[--db PATH]\n");
      return k == "--help" ? 0 : 2;
    }
  }
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(a.path + suffix);
  keepHeapMemory();
  QuadStore store(a.path);
#ifndef RKG_NO_OBSERVERS
  for (int i = 0; i < a.observers; ++i) store.addCommitObserver(std::make_shared<Outbox>());
#else
  if (a.observers) {
    std::fprintf(stderr, "built without commit observers\n");
    return 2;
  }
#endif
  TermId preds[16];
  {
    WriteTxn w = store.write();
    for (int i = 0; i < 16; ++i)
      preds[i] = w.intern(Term::iri("http://example.org/p" + std::to_string(i)));
    for (int i = 0; i < a.staticQuads; ++i)
      w.insert({w.intern(Term::iri("http://example.org/static" + std::to_string(i))), preds[15],
                integerIdRange(i, i).first, kDefaultGraph});
    w.commit();
  }
  WriterQueue::Options qo;
  qo.gather = std::chrono::microseconds(a.gatherUs);
  qo.realtimePriority = a.realtimePriority;  // as rkgd's realtime-priority
  WriterQueue queue(store, qo);

  std::mutex mu;
  std::vector<double> t2c, readMs;
  std::atomic<bool> stop{false};
  std::vector<std::thread> readers;
  for (int r = 0; r < a.readers; ++r)
    readers.emplace_back([&, r] {
      // As rkgd's query threads: nice 19 and SCHED_IDLE.
      setpriority(PRIO_PROCESS, 0, 19);
      sched_param sp{};
      pthread_setschedparam(pthread_self(), SCHED_IDLE, &sp);
      std::vector<double> mine;
      while (!stop) {
        auto t0 = Clock::now();
        {
          ReadTxn t = store.read();
          QuadPattern pat;
          pat.p = a.staticQuads ? preds[15] : preds[r % 7];
          const std::uint64_t cap = a.staticQuads ? UINT64_MAX : 2000;
          std::uint64_t n = 0;
          QuadCursor c = t.scan(pat);
          Quad q;
          while (n < cap && c.next(q)) ++n;
        }
        mine.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      }
      std::lock_guard lock(mu);
      readMs.insert(readMs.end(), mine.begin(), mine.end());
    });

  const auto start = Clock::now();
  const auto end =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(a.seconds));
  std::atomic<int> pending{0};
  std::uint64_t tick = 0;
  auto next = start;
  while (Clock::now() < end) {
    if (a.hz > 0) {
      next += std::chrono::nanoseconds(1000000000 / a.hz);
      std::this_thread::sleep_until(next);
    } else {
      while (pending > 64) std::this_thread::yield();
    }
    const auto posted = Clock::now();
    const std::uint64_t k = tick++;
    ++pending;
    queue.post(
        [&, k](WriteTxn& w) {
          TermId nodes[3];
          for (int n = 0; n < 3; ++n)
            nodes[n] = w.intern(
                Term::iri("http://example.org/e" + std::to_string(k) + "_" + std::to_string(n)));
          for (int i = 0; i < a.quads; ++i)
            w.insert(
                {nodes[i % 3], preds[i % 7],
                 integerIdRange(static_cast<std::int64_t>(k), static_cast<std::int64_t>(k)).first,
                 kDefaultGraph});
        },
        [&, posted](std::exception_ptr e, const CommitInfo&) {
          if (!e) {
            std::lock_guard lock(mu);
            t2c.push_back(std::chrono::duration<double, std::milli>(Clock::now() - posted).count());
          }
          --pending;
        });
  }
  queue.stop();
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  stop = true;
  for (auto& t : readers) t.join();
  auto s = queue.stats();
  std::printf(
      "ticks %zu in %.1f s (%.0f/s), commits %llu, observers %d, readers %d, writer %s\n"
      "tick-to-commit ms: p50 %.3f p90 %.3f p99 %.3f max %.3f\n",
      t2c.size(), wall, static_cast<double>(t2c.size()) / wall,
      static_cast<unsigned long long>(s.commits), a.observers, a.readers,
      queue.realtime() ? "SCHED_FIFO" : "normal", pct(t2c, 0.5), pct(t2c, 0.9), pct(t2c, 0.99),
      pct(t2c, 1.0));
  if (!readMs.empty())
    std::printf("reads %zu: ms p50 %.3f p99 %.3f\n", readMs.size(), pct(readMs, 0.5),
                pct(readMs, 0.99));
  HotCacheStats h = store.hotCacheStats();
  std::printf("hot cache: %llu arrays built, %llu resets\n",
              static_cast<unsigned long long>(h.builds), static_cast<unsigned long long>(h.resets));
  return 0;
}
