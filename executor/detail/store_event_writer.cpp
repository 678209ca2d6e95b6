// SPDX-License-Identifier: MIT
// StoreEventWriter: each tick batch is one write of the store's writer queue, so tick events
// are group-committed together with every other write and never interleave with them.
#include <algorithm>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <tuple>

#include "executor/conceptualizer.h"
#include "storage/clock.h"

namespace rkg::executor {

namespace {

/// A private queue lets this many ticks share a commit (a backlog commits in steps of this
/// size, so the latency of the ticks behind it is bounded by one step).
constexpr int kOwnQueueMaxBatch = 256;

std::uint32_t micros(std::chrono::steady_clock::duration d) {
  return static_cast<std::uint32_t>(
      std::max<std::int64_t>(0, std::chrono::duration_cast<std::chrono::microseconds>(d).count()));
}

}  // namespace

struct StoreEventWriter::Impl {
  std::unique_ptr<storage::WriterQueue> own;  // set when constructed over a store
  storage::WriterQueue& queue;
  Mode mode;
  std::size_t maxPendingQuads;

  mutable std::mutex mutex;
  std::condition_variable changed;
  std::size_t pendingQuads = 0;  // of batches handed over and not yet done
  std::size_t pendingBatches = 0;
  std::exception_ptr failure;    // the first failure not yet reported by flush()
  std::uint64_t lastCommit = 0;  // the queue's number of the last commit counted
  WriterStats stats;

  Impl(std::unique_ptr<storage::WriterQueue> o, storage::WriterQueue& q, Mode m, std::size_t max)
      : own(std::move(o)), queue(q), mode(m), maxPendingQuads(max) {}

  /// The write of one batch. It runs on the committing thread, possibly twice (a replay after
  /// another write of its transaction failed): everything it needs is in `batch`.
  static void write(const EventBatch& batch, storage::WriteTxn& txn, double cpu[2]) {
    const double c0 = storage::threadCpuSeconds();
    // The dictionary look-ups go through the connection's term cache, which a rollback
    // clears, so a replayed batch never sees ids of a transaction that did not commit.
    std::vector<storage::TermId> shared(batch.shared->terms.size(), 0);
    std::vector<storage::TermId> local;
    local.reserve(batch.local.size());
    for (const storage::Term& t : batch.local) local.push_back(txn.intern(t));
    auto id = [&](EventBatch::Ref r) {
      if (r & EventBatch::kLocal) return local[r & ~EventBatch::kLocal];
      storage::TermId& s = shared[r];
      if (s == 0) s = txn.intern(batch.shared->terms[r]);
      return s;
    };
    const storage::TermId g = id(0);
    std::vector<storage::Quad> quads;
    quads.reserve(batch.triples.size());
    for (const auto& t : batch.triples) quads.push_back({id(t[0]), id(t[1]), id(t[2]), g});
    // SPOG order: neighbouring inserts touch the same B-tree pages.
    std::sort(quads.begin(), quads.end(), [](const storage::Quad& a, const storage::Quad& b) {
      return std::tie(a.s, a.p, a.o, a.g) < std::tie(b.s, b.p, b.o, b.g);
    });
    const double c1 = storage::threadCpuSeconds();
    for (const storage::Quad& q : quads) txn.insert(q);
    cpu[0] += c1 - c0;
    cpu[1] += storage::threadCpuSeconds() - c1;
  }

  /// The batch is committed or failed: account it, release its room in the backlog.
  void done(std::size_t quads, std::chrono::steady_clock::time_point created, const double cpu[2],
            std::exception_ptr error, const storage::CommitInfo& c) {
    std::lock_guard lock(mutex);
    pendingQuads -= quads;
    pendingBatches -= 1;
    if (error) {
      // PerTick: submit() rethrows it itself.
      if (!failure && mode == Mode::GroupCommit) failure = error;
    } else {
      if (c.number != lastCommit) {  // the first of our batches in this transaction
        lastCommit = c.number;
        stats.commits += 1;
        stats.commit.add(micros(c.committed - c.start));
        stats.open.add(micros(c.opened - c.start));
        stats.cpuBegin += c.cpuBegin;
        stats.cpuCommit += c.cpuCommit;
      }
      stats.batches += 1;
      stats.quads += quads;
      stats.cpuEncode += cpu[0];
      stats.cpuInsert += cpu[1];
      stats.latency.add(micros(c.committed - created));
    }
    changed.notify_all();
  }
};

StoreEventWriter::StoreEventWriter(storage::WriterQueue& queue, Mode mode,
                                   std::size_t maxPendingQuads)
    : impl_(std::make_unique<Impl>(nullptr, queue, mode, maxPendingQuads)) {}

StoreEventWriter::StoreEventWriter(storage::QuadStore& store, Mode mode,
                                   std::size_t maxPendingQuads) {
  auto own = std::make_unique<storage::WriterQueue>(store, kOwnQueueMaxBatch);
  storage::WriterQueue& q = *own;
  impl_ = std::make_unique<Impl>(std::move(own), q, mode, maxPendingQuads);
}

StoreEventWriter::~StoreEventWriter() {
  // Every callback must have run before the state it touches goes away.
  std::unique_lock lock(impl_->mutex);
  impl_->changed.wait(lock, [&] { return impl_->pendingBatches == 0; });
}

storage::WriterQueue& StoreEventWriter::queue() const { return impl_->queue; }

void StoreEventWriter::submit(EventBatch batch) {
  const std::size_t quads = batch.triples.size();
  {
    std::unique_lock lock(impl_->mutex);
    // Back-pressure: wait while the backlog is full (a batch alone may exceed the bound).
    impl_->changed.wait(lock, [&] {
      return impl_->failure || impl_->pendingQuads == 0 ||
             impl_->pendingQuads + quads <= impl_->maxPendingQuads;
    });
    if (impl_->failure) std::rethrow_exception(impl_->failure);
    impl_->pendingQuads += quads;
    impl_->pendingBatches += 1;
  }
  // The batch and its CPU counters live in the write, which may run twice (a replay).
  struct State {
    EventBatch batch;
    double cpu[2] = {0, 0};
  };
  auto state = std::make_shared<State>();
  state->batch = std::move(batch);
  Impl* impl = impl_.get();
  auto write = [state](storage::WriteTxn& txn) {
    state->cpu[0] = state->cpu[1] = 0;
    Impl::write(state->batch, txn, state->cpu);
  };
  auto done = [impl, state, quads](std::exception_ptr error, const storage::CommitInfo& c) {
    impl->done(quads, state->batch.created, state->cpu, error, c);
  };
  if (impl_->mode == Mode::PerTick) {
    impl_->queue.run(write, done);  // rethrows the batch's failure
    return;
  }
  impl_->queue.post(write, done);
}

void StoreEventWriter::flush() {
  std::unique_lock lock(impl_->mutex);
  impl_->changed.wait(lock, [&] { return impl_->pendingBatches == 0; });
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
