// SPDX-License-Identifier: MIT
// A bounded hand-over of response chunks from a query thread to the HTTP thread.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

namespace rkg::server::detail {

/// One producer pushes chunks, one consumer pops them. push() blocks while more than
/// `capacity` bytes wait, so a slow client slows the query instead of filling memory.
class ChunkChannel {
 public:
  using Clock = std::chrono::steady_clock;
  explicit ChunkChannel(std::size_t capacity = 1u << 20) : capacity_(capacity) {}

  /// Producer: queues a chunk; false (the chunk dropped) after close(), when the producer
  /// should stop: `cancelled()` is set then, which the query engine polls.
  bool push(std::string_view chunk) {
    std::unique_lock lock(mu_);
    cv_.wait(lock, [&] { return closed_ || bytes_ < capacity_; });
    if (closed_) return false;
    chunks_.emplace_back(chunk);
    bytes_ += chunk.size();
    if (waitingFor_ > 0 && bytes_ >= waitingFor_) cv_.notify_all();
    return true;
  }
  /// Producer: no more chunks; `error` is the producer's failure, if any.
  void finish(std::exception_ptr error) {
    std::lock_guard lock(mu_);
    done_ = true;
    error_ = error;
    cv_.notify_all();
  }
  /// Consumer: waits until at least `bytes` are queued or the producer finished; after
  /// `patience`, one queued chunk is enough. Waiting for more than the first chunk lets a
  /// small answer go out whole, with its status, even when the producer flushes in pieces;
  /// the patience bounds how long a slow large answer waits for its first bytes. False when
  /// `deadline` passed first.
  bool waitForOutput(std::size_t bytes, std::optional<Clock::time_point> deadline,
                     std::chrono::milliseconds patience = std::chrono::milliseconds(50)) {
    std::unique_lock lock(mu_);
    waitingFor_ = bytes < 1 ? 1 : bytes;
    auto until = Clock::now() + patience;
    if (deadline && *deadline < until) until = *deadline;
    bool ready = cv_.wait_until(
        lock, until, [&] { return done_ || (!chunks_.empty() && bytes_ >= waitingFor_); });
    if (!ready) {
      waitingFor_ = 1;
      auto any = [&] { return done_ || !chunks_.empty(); };
      if (deadline) {
        ready = cv_.wait_until(lock, *deadline, any);
      } else {
        cv_.wait(lock, any);
        ready = true;
      }
    }
    waitingFor_ = 0;
    return ready;
  }
  /// Waits until the producer finished, at most until `until`; true when it did.
  bool waitFinished(Clock::time_point until) {
    std::unique_lock lock(mu_);
    return cv_.wait_until(lock, until, [&] { return done_; });
  }
  /// True when the producer finished (and so everything it made is queued).
  bool done() const {
    std::lock_guard lock(mu_);
    return done_;
  }
  std::exception_ptr error() const {
    std::lock_guard lock(mu_);
    return error_;
  }
  enum class Pop { Chunk, End, Late };
  /// Consumer: the next chunk, waiting for it until `deadline` (Late: none came by then);
  /// End once the producer finished and everything was popped.
  Pop pop(std::string& out, std::optional<Clock::time_point> deadline = std::nullopt) {
    std::unique_lock lock(mu_);
    waitingFor_ = 1;
    auto ready = [&] { return done_ || !chunks_.empty(); };
    bool arrived = true;
    if (deadline)
      arrived = cv_.wait_until(lock, *deadline, ready);
    else
      cv_.wait(lock, ready);
    waitingFor_ = 0;
    if (!arrived) return Pop::Late;
    if (chunks_.empty()) return Pop::End;
    out = std::move(chunks_.front());
    chunks_.pop_front();
    bytes_ -= out.size();
    cv_.notify_all();
    return Pop::Chunk;
  }
  /// Consumer: everything queued, concatenated (after done()).
  std::string drain() {
    std::lock_guard lock(mu_);
    std::string all;
    all.reserve(bytes_);
    for (auto& c : chunks_) all += c;
    chunks_.clear();
    bytes_ = 0;
    return all;
  }
  /// Consumer: stop the producer (its next push throws, `cancelled()` turns true).
  void close() {
    std::lock_guard lock(mu_);
    closed_ = true;
    cancelled_ = true;
    cv_.notify_all();
  }
  /// Set on close(): for engines that poll a cancellation flag.
  const std::atomic<bool>& cancelled() const { return cancelled_; }

 private:
  const std::size_t capacity_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::string> chunks_;
  std::size_t bytes_ = 0;
  /// The bytes the consumer waits for (0: not waiting): a push wakes it only then.
  std::size_t waitingFor_ = 0;
  bool done_ = false;
  bool closed_ = false;
  std::exception_ptr error_;
  std::atomic<bool> cancelled_{false};
};

}  // namespace rkg::server::detail
