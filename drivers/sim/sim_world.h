// SPDX-License-Identifier: MIT
// One simulated workcell: virtual clock, scene, Gen3 arm with gripper, eye-in-hand camera.
#pragma once

#include <memory>
#include <string>

#include "drivers/sim/sim_arm.h"
#include "drivers/sim/sim_camera.h"

namespace rkg::drivers::sim {

struct WorldOptions {
  ArmOptions arm;
  CameraOptions camera;
  unsigned seed = 0;  ///< 0: objects stay where the scene puts them; else randomised by jitter
};

class SimWorld {
 public:
  /// Takes the scene, randomises it when `options.seed` is set, and puts the arm at the
  /// scene's start (joint angles, or a tool pose solved from Kinova's home pose).
  explicit SimWorld(Scene scene, const WorldOptions& options = {});
  static std::unique_ptr<SimWorld> fromFile(const std::string& path,
                                            const WorldOptions& options = {});

  SimClock& clock() { return clock_; }
  Scene& scene() { return scene_; }
  SimArm& arm() { return *arm_; }
  SimCamera& camera() { return *camera_; }

 private:
  SimClock clock_;
  Scene scene_;
  std::unique_ptr<SimArm> arm_;
  std::unique_ptr<SimCamera> camera_;
};

}  // namespace rkg::drivers::sim
