// SPDX-License-Identifier: MIT
// Time as the control stack sees it: a real steady clock or a virtual one that runs the simulator.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

namespace rkg::drivers {

/// A source of time in seconds. Control loops sleep through it so that the same loop runs
/// against the real arm (wall time) or the simulator (virtual time, faster than real time).
class Clock {
 public:
  virtual ~Clock() = default;
  /// Seconds since the clock's epoch.
  virtual double now() const = 0;
  /// Lets `seconds` pass: sleeps on a real clock, integrates the simulation on a virtual one.
  virtual void sleepFor(double seconds) = 0;
};

/// Wall time from std::chrono::steady_clock.
class SteadyClock final : public Clock {
 public:
  SteadyClock();
  double now() const override;
  void sleepFor(double seconds) override;

 private:
  std::int64_t epochNs_;
};

/// A virtual clock that advances only when asked, in fixed steps (1 kHz by default). Each step
/// calls the registered steppers with the step length, which is how the simulator integrates.
/// One thread steps it (and registers steppers); `now()` and `ticks()` may be read from any.
class SimClock final : public Clock {
 public:
  using Stepper = std::function<void(double dt)>;

  explicit SimClock(double stepSeconds = 1e-3);
  double now() const override;
  /// Advances by whole steps until at least `seconds` have passed (a remainder carries over).
  void sleepFor(double seconds) override;
  /// Advances exactly one step.
  void step();
  double stepSeconds() const { return stepNs_ * 1e-9; }
  std::int64_t ticks() const { return ticks_.load(std::memory_order_relaxed); }
  /// Registers a callback run on every step; returns its id.
  int addStepper(Stepper stepper);
  void removeStepper(int id);

 private:
  std::int64_t stepNs_;
  std::atomic<std::int64_t> nowNs_{0};
  std::int64_t debtNs_ = 0;
  std::atomic<std::int64_t> ticks_{0};
  int nextId_ = 0;
  std::vector<std::pair<int, Stepper>> steppers_;
};

}  // namespace rkg::drivers
