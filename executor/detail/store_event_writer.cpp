// SPDX-License-Identifier: MIT
// StoreEventWriter: tick batches into the quad store, per tick or group-committed by a
// writer thread, with term ids of each task's shared terms cached between commits.
#include <time.h>

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <tuple>

#include "executor/conceptualizer.h"

namespace rkg::executor {

namespace {

/// A backlog commits in steps of at most this many ticks instead of one ever-growing
/// transaction (the latency of the ticks behind it is bounded by one step).
constexpr std::size_t kMaxBatchesPerCommit = 256;
/// Shared tables of this many tasks keep their ids (one runs at a time; a few may overlap).
constexpr std::size_t kCachedTables = 8;

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

std::uint32_t micros(std::chrono::steady_clock::duration d) {
  return static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(d).count());
}

}  // namespace

struct StoreEventWriter::Impl {
  /// The ids of one task's shared terms.
  struct Table {
    std::shared_ptr<const SharedTerms> terms;
    std::vector<storage::TermId> ids;
  };

  storage::QuadStore& store;
  Mode mode;
  std::size_t maxPendingQuads;
  mutable std::mutex mutex;
  std::condition_variable wake, idle, space;
  std::deque<EventBatch> pending;
  std::size_t pendingQuads = 0;  // triples in `pending` (not those being committed)
  bool busy = false;
  bool stopping = false;
  std::exception_ptr failure;
  WriterStats stats;
  std::thread thread;

  // Touched only by the committing thread (the writer thread, or a PerTick submitter under
  // the mutex). `cache` holds ids from committed transactions only; `fresh` the ids interned
  // by the transaction in progress.
  std::vector<Table> cache, fresh;
  std::vector<storage::Quad> quads;
  std::vector<storage::TermId> local;

  Impl(storage::QuadStore& s, Mode m, std::size_t maxPending)
      : store(s), mode(m), maxPendingQuads(maxPending) {}

  const std::vector<storage::TermId>& sharedIds(const EventBatch& b, storage::WriteTxn& txn) {
    for (const Table& t : cache)
      if (t.terms == b.shared) return t.ids;
    for (const Table& t : fresh)
      if (t.terms == b.shared) return t.ids;
    Table t{b.shared, {}};
    t.ids.reserve(b.shared->terms.size());
    for (const storage::Term& term : b.shared->terms) t.ids.push_back(txn.intern(term));
    fresh.push_back(std::move(t));
    return fresh.back().ids;
  }

  /// What one commit did, accounted into `stats` under the mutex.
  struct Commit {
    std::uint64_t quads = 0;
    std::chrono::steady_clock::time_point start, opened, end;
    double cpu[4] = {};  // begin, encode, insert, commit
  };

  /// Writes `batches` in one transaction.
  Commit commit(const std::deque<EventBatch>& batches) {
    const auto wall0 = std::chrono::steady_clock::now();
    const double c0 = threadCpuSeconds();
    auto txn = store.write();
    const auto opened = std::chrono::steady_clock::now();
    const double c1 = threadCpuSeconds();
    quads.clear();
    fresh.clear();
    for (const EventBatch& b : batches) {
      const std::vector<storage::TermId>& ids = sharedIds(b, txn);
      local.clear();
      for (const storage::Term& t : b.local) local.push_back(txn.intern(t));
      const storage::TermId g = ids[0];
      auto id = [&](EventBatch::Ref r) {
        return (r & EventBatch::kLocal) ? local[r & ~EventBatch::kLocal] : ids[r];
      };
      for (const auto& t : b.triples) quads.push_back({id(t[0]), id(t[1]), id(t[2]), g});
    }
    // SPOG order: neighbouring inserts touch the same B-tree pages.
    std::sort(quads.begin(), quads.end(), [](const storage::Quad& a, const storage::Quad& b) {
      return std::tie(a.s, a.p, a.o, a.g) < std::tie(b.s, b.p, b.o, b.g);
    });
    const double c2 = threadCpuSeconds();
    for (const storage::Quad& q : quads) txn.insert(q);
    const double c3 = threadCpuSeconds();
    txn.commit();
    const double c4 = threadCpuSeconds();
    for (Table& t : fresh) {
      if (cache.size() >= kCachedTables) cache.erase(cache.begin());
      cache.push_back(std::move(t));
    }
    fresh.clear();
    return {quads.size(),
            wall0,
            opened,
            std::chrono::steady_clock::now(),
            {c1 - c0, c2 - c1, c3 - c2, c4 - c3}};
  }

  void account(const std::deque<EventBatch>& batches, const Commit& c) {
    stats.cpuBegin += c.cpu[0];
    stats.cpuEncode += c.cpu[1];
    stats.cpuInsert += c.cpu[2];
    stats.cpuCommit += c.cpu[3];
    stats.commitMicros.push_back(micros(c.end - c.start));
    stats.openMicros.push_back(micros(c.opened - c.start));
    stats.commits += 1;
    stats.batches += batches.size();
    stats.quads += c.quads;
    for (const EventBatch& b : batches) stats.latencyMicros.push_back(micros(c.end - b.created));
  }

  void forgetIds() {
    cache.clear();
    fresh.clear();
  }

  void run() {
    std::unique_lock lock(mutex);
    std::deque<EventBatch> batches;
    for (;;) {
      wake.wait(lock, [&] { return stopping || !pending.empty(); });
      if (pending.empty()) return;
      // Latency first: whatever is pending when the writer becomes free is committed at once,
      // so a quiet writer commits every tick and a busy one groups the ticks that waited.
      batches.clear();
      if (pending.size() <= kMaxBatchesPerCommit) {
        batches.swap(pending);
        pendingQuads = 0;
      } else {
        for (std::size_t i = 0; i < kMaxBatchesPerCommit; ++i) {
          pendingQuads -= pending.front().triples.size();
          batches.push_back(std::move(pending.front()));
          pending.pop_front();
        }
      }
      space.notify_all();
      busy = true;
      lock.unlock();
      std::exception_ptr error;
      Commit done;
      try {
        done = commit(batches);
      } catch (...) {
        error = std::current_exception();
        forgetIds();
      }
      lock.lock();
      busy = false;
      if (error) {
        if (!failure) failure = error;
        space.notify_all();
      } else {
        account(batches, done);
      }
      idle.notify_all();
    }
  }
};

StoreEventWriter::StoreEventWriter(storage::QuadStore& store, Mode mode,
                                   std::size_t maxPendingQuads)
    : impl_(std::make_unique<Impl>(store, mode, maxPendingQuads)) {
  if (mode == Mode::GroupCommit) impl_->thread = std::thread([this] { impl_->run(); });
}

StoreEventWriter::~StoreEventWriter() {
  if (impl_->thread.joinable()) {
    {
      std::lock_guard lock(impl_->mutex);
      impl_->stopping = true;
    }
    impl_->wake.notify_all();
    impl_->thread.join();
  }
}

void StoreEventWriter::submit(EventBatch batch) {
  if (impl_->mode == Mode::PerTick) {
    std::deque<EventBatch> one;
    one.push_back(std::move(batch));
    std::lock_guard lock(impl_->mutex);  // also serialises concurrent submitters
    try {
      impl_->account(one, impl_->commit(one));
    } catch (...) {
      impl_->forgetIds();
      throw;
    }
    return;
  }
  std::unique_lock lock(impl_->mutex);
  // Back-pressure: wait while the backlog is full (a batch alone may exceed the bound).
  impl_->space.wait(lock, [&] {
    return impl_->failure || impl_->pendingQuads == 0 ||
           impl_->pendingQuads + batch.triples.size() <= impl_->maxPendingQuads;
  });
  if (impl_->failure) std::rethrow_exception(impl_->failure);
  impl_->pendingQuads += batch.triples.size();
  impl_->pending.push_back(std::move(batch));
  impl_->wake.notify_one();
}

void StoreEventWriter::flush() {
  std::unique_lock lock(impl_->mutex);
  impl_->idle.wait(lock, [&] { return impl_->pending.empty() && !impl_->busy; });
  if (impl_->failure) {
    auto f = impl_->failure;
    impl_->failure = nullptr;
    std::rethrow_exception(f);
  }
}

WriterStats StoreEventWriter::stats() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->stats;
}

}  // namespace rkg::executor
