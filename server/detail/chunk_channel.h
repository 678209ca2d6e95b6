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
#include <string>
#include <string_view>

namespace rkg::server::detail {

/// Thrown in the producer when the consumer has gone (client disconnected).
struct ChannelClosed {};

/// One producer pushes chunks, one consumer pops them. push() blocks while more than
/// `capacity` bytes wait, so a slow client slows the query instead of filling memory.
class ChunkChannel {
 public:
  explicit ChunkChannel(std::size_t capacity = 1u << 20) : capacity_(capacity) {}

  /// Producer: queues a chunk; throws ChannelClosed after close().
  void push(std::string_view chunk) {
    std::unique_lock lock(mu_);
    cv_.wait(lock, [&] { return closed_ || bytes_ < capacity_; });
    if (closed_) throw ChannelClosed{};
    chunks_.emplace_back(chunk);
    bytes_ += chunk.size();
    if (waitingFor_ > 0 && bytes_ >= waitingFor_) cv_.notify_all();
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
  /// the patience bounds how long a slow large answer waits for its first bytes.
  void waitForOutput(std::size_t bytes = 1,
                     std::chrono::milliseconds patience = std::chrono::milliseconds(50)) {
    std::unique_lock lock(mu_);
    waitingFor_ = bytes < 1 ? 1 : bytes;
    if (!cv_.wait_for(lock, patience,
                      [&] { return done_ || (!chunks_.empty() && bytes_ >= waitingFor_); })) {
      waitingFor_ = 1;
      cv_.wait(lock, [&] { return done_ || !chunks_.empty(); });
    }
    waitingFor_ = 0;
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
  /// Consumer: the next chunk, waiting for it; false at the end.
  bool pop(std::string& out) {
    std::unique_lock lock(mu_);
    waitingFor_ = 1;
    cv_.wait(lock, [&] { return done_ || !chunks_.empty(); });
    waitingFor_ = 0;
    if (chunks_.empty()) return false;
    out = std::move(chunks_.front());
    chunks_.pop_front();
    bytes_ -= out.size();
    cv_.notify_all();
    return true;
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
