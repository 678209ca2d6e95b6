// SPDX-License-Identifier: MIT
// Steady and virtual clocks.
#include "drivers/clock.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

namespace rkg::drivers {

namespace {
std::int64_t steadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

SteadyClock::SteadyClock() : epochNs_(steadyNs()) {}

double SteadyClock::now() const { return (steadyNs() - epochNs_) * 1e-9; }

void SteadyClock::sleepFor(double seconds) {
  if (seconds > 0) std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
}

SimClock::SimClock(double stepSeconds)
    : stepNs_(std::max<std::int64_t>(1, std::llround(stepSeconds * 1e9))) {}

double SimClock::now() const { return nowNs_.load(std::memory_order_relaxed) * 1e-9; }

void SimClock::sleepFor(double seconds) {
  if (!(seconds > 0)) return;
  debtNs_ += std::llround(seconds * 1e9);
  while (debtNs_ >= stepNs_ / 2) {
    step();
    debtNs_ -= stepNs_;
  }
}

void SimClock::step() {
  nowNs_.fetch_add(stepNs_, std::memory_order_relaxed);
  ticks_.fetch_add(1, std::memory_order_relaxed);
  const double dt = stepNs_ * 1e-9;
  for (auto& [id, stepper] : steppers_) stepper(dt);
}

int SimClock::addStepper(Stepper stepper) {
  steppers_.emplace_back(nextId_, std::move(stepper));
  return nextId_++;
}

void SimClock::removeStepper(int id) {
  std::erase_if(steppers_, [id](const auto& s) { return s.first == id; });
}

}  // namespace rkg::drivers
