// SPDX-License-Identifier: MIT
// StoreEventWriter: tick batches into the quad store, per tick or group-committed by a
// writer thread, with term ids of each task's shared terms cached between commits.
#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <thread>
#include <tuple>

#include "executor/conceptualizer.h"

namespace rkg::executor {

namespace {
constexpr std::size_t kMaxBatchesPerCommit = 256;
}  // namespace

struct StoreEventWriter::Impl {
  storage::QuadStore& store;
  Mode mode;
  mutable std::mutex mutex;
  std::condition_variable wake, idle;
  std::deque<EventBatch> pending;
  bool busy = false;
  bool stopping = false;
  std::exception_ptr failure;
  WriterStats stats;
  // Ids of shared terms, per table (kept alive by the shared_ptr); only committed ids.
  std::map<const SharedTerms*,
           std::pair<std::shared_ptr<const SharedTerms>, std::vector<storage::TermId>>>
      cache;
  std::thread thread;

  Impl(storage::QuadStore& s, Mode m) : store(s), mode(m) {}

  /// Writes `batches` in one transaction. Called with the mutex released.
  std::uint64_t commit(std::deque<EventBatch>& batches) {
    auto txn = store.write();
    std::vector<storage::Quad> quads;  // sorted before insertion, for B-tree locality
    std::map<const SharedTerms*, std::vector<storage::TermId>> fresh;
    for (const EventBatch& b : batches) {
      const SharedTerms* key = b.shared.get();
      std::vector<storage::TermId>* ids = nullptr;
      auto it = cache.find(key);
      if (it != cache.end()) {
        ids = &it->second.second;
      } else {
        auto f = fresh.find(key);
        if (f == fresh.end()) {
          std::vector<storage::TermId> v;
          v.reserve(b.shared->terms.size());
          for (const storage::Term& t : b.shared->terms) v.push_back(txn.intern(t));
          f = fresh.emplace(key, std::move(v)).first;
        }
        ids = &f->second;
      }
      std::vector<storage::TermId> local;
      local.reserve(b.local.size());
      for (const storage::Term& t : b.local) local.push_back(txn.intern(t));
      auto id = [&](EventBatch::Ref r) {
        return (r & EventBatch::kLocal) ? local[r & ~EventBatch::kLocal] : (*ids)[r];
      };
      const storage::TermId g = (*ids)[0];
      for (const auto& t : b.triples) quads.push_back({id(t[0]), id(t[1]), id(t[2]), g});
    }
    std::sort(quads.begin(), quads.end(), [](const storage::Quad& a, const storage::Quad& b) {
      return std::tie(a.s, a.p, a.o, a.g) < std::tie(b.s, b.p, b.o, b.g);
    });
    for (const storage::Quad& q : quads) txn.insert(q);
    txn.commit();
    for (auto& [key, ids] : fresh) {
      for (const EventBatch& b : batches) {
        if (b.shared.get() == key) {
          if (cache.size() > 8) cache.clear();
          cache.emplace(key, std::make_pair(b.shared, std::move(ids)));
          break;
        }
      }
    }
    return quads.size();
  }

  void account(const std::deque<EventBatch>& batches, std::uint64_t quads) {
    const auto now = std::chrono::steady_clock::now();
    stats.commits += 1;
    stats.batches += batches.size();
    stats.quads += quads;
    for (const EventBatch& b : batches)
      stats.latencyMicros.push_back(static_cast<std::uint32_t>(
          std::chrono::duration_cast<std::chrono::microseconds>(now - b.created).count()));
  }

  void run() {
    std::unique_lock lock(mutex);
    for (;;) {
      wake.wait(lock, [&] { return stopping || !pending.empty(); });
      if (pending.empty()) return;
      // At most kMaxBatchesPerCommit ticks per transaction, so a backlog commits in bounded
      // steps instead of one ever-growing transaction.
      std::deque<EventBatch> batches;
      if (pending.size() <= kMaxBatchesPerCommit) {
        batches.swap(pending);
      } else {
        for (std::size_t i = 0; i < kMaxBatchesPerCommit; ++i) {
          batches.push_back(std::move(pending.front()));
          pending.pop_front();
        }
      }
      busy = true;
      lock.unlock();
      std::uint64_t quads = 0;
      std::exception_ptr error;
      try {
        quads = commit(batches);
      } catch (...) {
        error = std::current_exception();
        cache.clear();
      }
      lock.lock();
      busy = false;
      if (error) {
        if (!failure) failure = error;
      } else {
        account(batches, quads);
      }
      idle.notify_all();
    }
  }
};

StoreEventWriter::StoreEventWriter(storage::QuadStore& store, Mode mode)
    : impl_(std::make_unique<Impl>(store, mode)) {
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
      impl_->cache.clear();
      throw;
    }
    return;
  }
  std::lock_guard lock(impl_->mutex);
  if (impl_->failure) std::rethrow_exception(impl_->failure);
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
