// SPDX-License-Identifier: MIT
// The time source the engine reads: the steady clock on a robot, a virtual clock in tests and
// in the simulator, so that time-outs run faster than real time.
#pragma once

#include <atomic>
#include <chrono>

namespace rkg::executor::bt {

/// A monotonic time source. The engine reads it once per root tick.
class Clock {
 public:
  using Duration = std::chrono::nanoseconds;
  using TimePoint = std::chrono::time_point<std::chrono::steady_clock, Duration>;
  virtual ~Clock() = default;
  virtual TimePoint now() const = 0;
};

/// std::chrono::steady_clock.
class SteadyClock final : public Clock {
 public:
  TimePoint now() const override { return std::chrono::steady_clock::now(); }
  /// A process-wide instance, the default clock of a tree.
  static const SteadyClock& instance();
};

/// A clock that moves only when told to. Safe to read from one thread while another advances it.
class VirtualClock final : public Clock {
 public:
  explicit VirtualClock(TimePoint start = TimePoint{}) : ns_(start.time_since_epoch().count()) {}
  TimePoint now() const override {
    return TimePoint{Duration{ns_.load(std::memory_order_acquire)}};
  }
  void advance(Duration by) { ns_.fetch_add(by.count(), std::memory_order_acq_rel); }
  void set(TimePoint t) { ns_.store(t.time_since_epoch().count(), std::memory_order_release); }

 private:
  std::atomic<Duration::rep> ns_;
};

}  // namespace rkg::executor::bt
