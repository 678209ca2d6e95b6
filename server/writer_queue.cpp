// SPDX-License-Identifier: MIT
// Group commit: the writer thread drains the queue in batches, one transaction per batch.
#include "server/writer_queue.h"

#include <exception>
#include <vector>

namespace rkg::server {

WriterQueue::WriterQueue(storage::QuadStore& store, int maxBatch)
    : store_(store), maxBatch_(maxBatch < 1 ? 1 : maxBatch), thread_([this] { loop(); }) {}

WriterQueue::~WriterQueue() { stop(); }

std::future<void> WriterQueue::submit(Write write) {
  Item item{std::move(write), {}};
  std::future<void> f = item.done.get_future();
  {
    std::lock_guard lock(mu_);
    if (stopping_) {
      item.done.set_exception(std::make_exception_ptr(WriterStopped()));
      return f;
    }
    queue_.push_back(std::move(item));
  }
  wake_.notify_one();
  return f;
}

void WriterQueue::run(Write write) {
  std::future<void> f;
  {
    std::unique_lock lock(mu_);
    if (stopping_) throw WriterStopped();
    if (busy_ || !queue_.empty()) {
      Item item{std::move(write), {}};
      f = item.done.get_future();
      queue_.push_back(std::move(item));
      lock.unlock();
      wake_.notify_one();
      f.get();
      return;
    }
    busy_ = true;
  }
  std::deque<Item> batch;
  batch.push_back(Item{std::move(write), {}});
  f = batch.front().done.get_future();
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
  try {
    for (;;) {
      storage::WriteTxn txn = store_.write();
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
      txn.commit();
      break;
    }
  } catch (...) {  // opening or committing the transaction failed: every write failed
    auto ep = std::current_exception();
    for (auto& f : failed)
      if (!f) f = ep;
  }
  std::uint64_t ok = 0, bad = 0;
  for (std::size_t i = 0; i < batch.size(); ++i) {
    if (failed[i]) {
      ++bad;
      batch[i].done.set_exception(failed[i]);
    } else {
      ++ok;
    }
  }
  {
    std::lock_guard lock(mu_);
    stats_.writes += ok;
    stats_.failed += bad;
    stats_.replays += replays;
    if (ok > 0) ++stats_.commits;
  }
  for (std::size_t i = 0; i < batch.size(); ++i)
    if (!failed[i]) batch[i].done.set_value();
}

}  // namespace rkg::server
