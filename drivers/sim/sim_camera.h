// SPDX-License-Identifier: MIT
// The simulated eye-in-hand camera: a RealSense-D405-like pinhole on the Gen3 bracelet.
#pragma once

#include <mutex>
#include <optional>

#include "drivers/camera.h"
#include "drivers/sim/renderer.h"
#include "drivers/sim/sim_arm.h"

namespace rkg::drivers::sim {

struct CameraOptions {
  Intrinsics intrinsics{640, 480, 393.0, 393.0, 313.0, 241.0};
  double fps = 30;
  /// Camera pose in the tool (TCP) frame: looking along the tool z axis, 8 cm off the gripper
  /// axis on the tool's -y side and 16 cm behind the pads, so the fingers show at the bottom.
  Eigen::Isometry3d mount = defaultMount();
  RenderOptions render;

  static Eigen::Isometry3d defaultMount();
};

/// Any thread may grab (renders are serialised; each copies the poses under the arm's state
/// mutex and draws outside it).
class SimCamera final : public Camera {
 public:
  SimCamera(SimClock& clock, const Scene& scene, const SimArm& arm,
            const CameraOptions& options = {});
  Intrinsics intrinsics() const override { return options_.intrinsics; }
  /// Renders a new frame once per camera period of virtual time; in between returns the last.
  Frame grab() override;
  /// Renders the current state now, whatever the frame period.
  Frame renderNow();
  Eigen::Isometry3d worldFromCamera() const;
  const CameraOptions& options() const { return options_; }

 private:
  Frame renderLocked();

  SimClock& clock_;
  const Scene& scene_;
  const SimArm& arm_;
  CameraOptions options_;
  Renderer renderer_;
  std::mutex mutex_;            ///< one render at a time; guards what follows
  std::optional<Scene> drawn_;  ///< the scene as last drawn: poses copied from `scene_`
  Frame last_;
  long lastSlot_ = -1;
  long sequence_ = 0;
};

}  // namespace rkg::drivers::sim
