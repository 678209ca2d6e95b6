// SPDX-License-Identifier: MIT
// Readers on other threads while the control thread moves the arm: the state reads of a
// Workcell (driver, safety layer, camera, truth, clock) hammered from 4 threads. Run under
// -fsanitize=thread to find races; on its own it checks that every read is sane.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <thread>
#include <vector>

#include "drivers/workcell.h"

namespace rkg::drivers::test {

struct HammerResult {
  long reads = 0;              ///< state reads over all readers
  long frames = 0;             ///< camera frames grabbed by the camera reader
  long distinctPositions = 0;  ///< joint-7 positions a reader saw change (the arm moved)
  bool sane = true;            ///< every value finite, time never went back
};

/// Runs `move` on this thread while 4 threads read `cell`'s state until it returns: three read
/// the driver (joints, tool pose, gripper, fault), the safety status, the truth and the clock;
/// one grabs camera frames. `move` is told whether the readers have done enough yet (20 state
/// reads and 3 frames: a render takes 0.1-0.6 s on a loaded machine).
inline HammerResult hammer(Workcell& cell, const std::string& object,
                           const std::function<void(const std::function<bool()>& enough)>& move) {
  std::atomic<bool> done{false};
  std::atomic<long> reads{0}, frames{0}, distinct{0};
  std::atomic<bool> sane{true};
  std::vector<std::thread> readers;
  for (int r = 0; r < 4; ++r) {
    readers.emplace_back([&, r] {
      double lastTime = -1, lastQ = 1e9;
      while (!done.load()) {
        if (r == 3) {
          const Frame f = cell.camera().grab();
          if (f.color.empty() || f.timestamp < lastTime) sane = false;
          lastTime = f.timestamp;
          ++frames;
          continue;
        }
        const JointState s = cell.robot().jointState();
        const Pose p = cell.robot().toolPose();
        const double g = cell.robot().gripperPosition();
        const safety::SafetyStatus st = cell.robot().status();
        (void)cell.robot().fault();
        const double now = cell.clock().now();
        bool ok = s.position.size() == 7 && s.velocity.size() == 7 && s.timestamp >= lastTime &&
                  std::isfinite(g) && std::isfinite(now) && st.watchdogTrips >= 0;
        for (double x : s.position) ok = ok && std::isfinite(x);
        for (double x : p.position) ok = ok && std::isfinite(x) && std::abs(x) < 2;
        if (const SceneTruth* t = cell.truth()) {
          (void)t->heldObject();
          (void)t->containerOf(object);
        }
        if (!ok) sane = false;
        lastTime = s.timestamp;
        if (s.position.size() == 7 && s.position[6] != lastQ) {
          lastQ = s.position[6];
          ++distinct;
        }
        ++reads;
        // As often as an HTTP client could ask, not a spin that starves the renderer's threads.
        std::this_thread::sleep_for(std::chrono::microseconds(50));
      }
    });
  }
  move([&] { return reads.load() >= 20 && frames.load() >= 3; });
  done = true;
  for (std::thread& t : readers) t.join();
  return {reads.load(), frames.load(), distinct.load(), sane.load()};
}

/// The control thread's part of a hammer run: velocity commands at 15 Hz until the readers have
/// done enough (200 s at most), then a stop, a blocking move and the gripper.
inline void moveArm(Workcell& cell, const std::function<bool()>& enough) {
  for (int i = 0; i < 3000 && (i < 15 || !enough()); ++i) {
    cell.robot().sendJointVelocities(
        std::vector<double>{0, 0, 0, 0, 0, 0, (i / 75) % 2 ? -0.4 : 0.4});
    cell.clock().sleepFor(1.0 / 15);
  }
  cell.robot().stop();
  cell.robot().moveRelative(Pose{{0, 0, 0.04}, {1, 0, 0, 0}}, ReferenceFrame::Base);
  cell.robot().setGripper(0.5);
  cell.robot().setGripper(0.0);
}

}  // namespace rkg::drivers::test
