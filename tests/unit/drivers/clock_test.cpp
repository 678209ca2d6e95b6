// SPDX-License-Identifier: MIT
// The virtual clock steps at its fixed rate and drives registered steppers.
#include "drivers/clock.h"

#include <gtest/gtest.h>

namespace rkg::drivers {

TEST(SimClock, SleepRunsSteppersAtOneKilohertz) {
  SimClock clock;
  int steps = 0;
  double sum = 0;
  clock.addStepper([&](double dt) {
    ++steps;
    sum += dt;
  });
  clock.sleepFor(0.25);
  EXPECT_EQ(steps, 250);
  EXPECT_NEAR(sum, 0.25, 1e-12);
  EXPECT_NEAR(clock.now(), 0.25, 1e-12);
  EXPECT_EQ(clock.ticks(), 250);
}

TEST(SimClock, FractionalSleepsCarryOver) {
  SimClock clock;
  for (int i = 0; i < 30; ++i) clock.sleepFor(1.0 / 30.0);
  EXPECT_NEAR(clock.now(), 1.0, 1e-3);
}

TEST(SimClock, RemovedStepperIsNotCalled) {
  SimClock clock;
  int a = 0, b = 0;
  const int ida = clock.addStepper([&](double) { ++a; });
  clock.addStepper([&](double) { ++b; });
  clock.step();
  clock.removeStepper(ida);
  clock.step();
  EXPECT_EQ(a, 1);
  EXPECT_EQ(b, 2);
}

TEST(SteadyClock, Advances) {
  SteadyClock clock;
  const double t0 = clock.now();
  clock.sleepFor(0.002);
  EXPECT_GT(clock.now(), t0);
}

}  // namespace rkg::drivers
