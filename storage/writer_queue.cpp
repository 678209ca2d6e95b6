// SPDX-License-Identifier: MIT
// Group commit: the writer thread drains the queue in batches, one transaction per batch.
#include "storage/writer_queue.h"

#include <time.h>

#include <algorithm>
#include <vector>

namespace rkg::storage {
namespace {

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

}  // namespace

WriterQueue::WriterQueue(QuadStore& store, int maxBatch)
    : store_(store), maxBatch_(maxBatch < 1 ? 1 : maxBatch), thread_([this] { loop(); }) {}

WriterQueue::~WriterQueue() { stop(); }

bool WriterQueue::enqueue(Item& item) {
  {
    std::lock_guard lock(mu_);
    if (stopping_) return false;
    queue_.push_back(std::move(item));
  }
  wake_.notify_one();
  return true;
}

std::future<void> WriterQueue::submit(Write write) {
  Item item{std::move(write), {}, {}, true};
  std::future<void> f = item.promise.get_future();
  if (!enqueue(item)) item.promise.set_exception(std::make_exception_ptr(WriterStopped()));
  return f;
}

void WriterQueue::post(Write write, Done done) {
  Item item{std::move(write), std::move(done), {}, false};
  if (!enqueue(item) && item.done) item.done(std::make_exception_ptr(WriterStopped()), {});
}

void WriterQueue::run(Write write, Done done) {
  Item item{std::move(write), std::move(done), {}, true};
  std::future<void> f = item.promise.get_future();
  {
    std::unique_lock lock(mu_);
    if (stopping_) throw WriterStopped();
    if (busy_ || !queue_.empty()) {
      queue_.push_back(std::move(item));
      lock.unlock();
      wake_.notify_one();
      f.get();
      return;
    }
    busy_ = true;
  }
  std::deque<Item> batch;
  batch.push_back(std::move(item));
  try {
    runBatch(batch);
  } catch (...) {
    finishBatch();
    throw;
  }
  finishBatch();
  f.get();
}

void WriterQueue::finishBatch() {
  bool more;
  {
    std::lock_guard lock(mu_);
    busy_ = false;
    more = !queue_.empty() || stopping_;
  }
  if (more) wake_.notify_all();
}

void WriterQueue::stop() {
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

WriterQueue::Stats WriterQueue::stats() const {
  std::lock_guard lock(mu_);
  Stats s = stats_;
  s.queued = queue_.size();
  return s;
}

void WriterQueue::loop() {
  for (;;) {
    std::deque<Item> batch;
    {
      std::unique_lock lock(mu_);
      wake_.wait(lock, [&] { return !busy_ && (stopping_ || !queue_.empty()); });
      if (queue_.empty()) return;  // stopping and drained
      busy_ = true;
      while (!queue_.empty() && static_cast<int>(batch.size()) < maxBatch_) {
        batch.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
    }
    runBatch(batch);
    std::lock_guard lock(mu_);
    busy_ = false;
  }
}

void WriterQueue::runBatch(std::deque<Item>& batch) {
  // failed[i] holds the exception of write i; a failure rolls the batch back and replays the
  // writes that have not failed, until a pass runs clean.
  std::vector<std::exception_ptr> failed(batch.size());
  std::uint64_t replays = 0;
  CommitInfo info;
  bool committed = false;
  try {
    for (;;) {
      info.start = std::chrono::steady_clock::now();
      const double cpu0 = threadCpuSeconds();
      WriteTxn txn = store_.write();
      info.opened = std::chrono::steady_clock::now();
      info.cpuBegin = threadCpuSeconds() - cpu0;
      bool clean = true;
      for (std::size_t i = 0; i < batch.size() && clean; ++i) {
        if (failed[i]) continue;
        try {
          batch[i].write(txn);
        } catch (...) {
          failed[i] = std::current_exception();
          clean = false;
        }
      }
      if (!clean) {
        txn.rollback();
        ++replays;
        continue;
      }
      if (std::all_of(failed.begin(), failed.end(), [](const auto& f) { return bool(f); })) {
        txn.rollback();  // nothing left to commit
        break;
      }
      const double cpu1 = threadCpuSeconds();
      txn.commit();
      info.cpuCommit = threadCpuSeconds() - cpu1;
      info.committed = std::chrono::steady_clock::now();
      committed = true;
      break;
    }
  } catch (...) {  // opening or committing the transaction failed: every write failed
    auto ep = std::current_exception();
    for (auto& f : failed)
      if (!f) f = ep;
  }
  std::uint64_t ok = 0, bad = 0;
  for (const auto& f : failed) (f ? bad : ok) += 1;
  info.writes = static_cast<std::size_t>(ok);
  {
    std::lock_guard lock(mu_);
    stats_.writes += ok;
    stats_.failed += bad;
    stats_.replays += replays;
    if (committed) info.number = ++stats_.commits;
  }
  for (std::size_t i = 0; i < batch.size(); ++i) {
    Item& item = batch[i];
    if (item.done) {
      try {
        item.done(failed[i], info);
      } catch (...) {  // a callback's failure is its own; the write's outcome stands
      }
    }
    if (item.hasPromise) {
      if (failed[i])
        item.promise.set_exception(failed[i]);
      else
        item.promise.set_value();
    }
  }
}

}  // namespace rkg::storage
