// SPDX-License-Identifier: MIT
// Eye-in-hand camera rendering the scene and the gripper.
#include "drivers/sim/sim_camera.h"

#include <cmath>

namespace rkg::drivers::sim {

Eigen::Isometry3d CameraOptions::defaultMount() {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.translation() = Eigen::Vector3d(0, -0.08, -0.16);
  return m;
}

SimCamera::SimCamera(SimClock& clock, const Scene& scene, const SimArm& arm,
                     const CameraOptions& options)
    : clock_(clock),
      scene_(scene),
      arm_(arm),
      options_(options),
      renderer_(options.intrinsics, options.render) {}

Eigen::Isometry3d SimCamera::worldFromCamera() const {
  return arm_.toolIsometry() * options_.mount;
}

Frame SimCamera::renderNow() {
  const std::lock_guard lock(mutex_);
  return renderLocked();
}

Frame SimCamera::renderLocked() {
  // The poses are copied under the arm's mutex and drawn outside it, so that a grab on another
  // thread does not hold the simulation up (meshes never change: they are copied once).
  Eigen::Isometry3d tool;
  double opening = 0;
  {
    const std::lock_guard state(arm_.stateMutex());
    if (!drawn_) drawn_ = scene_;
    for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
      drawn_->objects[i].pose = scene_.objects[i].pose;
      drawn_->objects[i].joint = scene_.objects[i].joint;
    }
    tool = arm_.toolLocked();
    opening = arm_.openingLocked();
  }
  const Mesh gripper = arm_.gripper().mesh(opening);
  const std::vector<Renderer::Extra> extras{{&gripper, tool}};
  Frame f;
  renderer_.render(*drawn_, extras, tool * options_.mount, ++sequence_, f);
  f.timestamp = clock_.now();
  return f;
}

Frame SimCamera::grab() {
  const std::lock_guard lock(mutex_);
  const long slot = static_cast<long>(std::floor(clock_.now() * options_.fps + 1e-9));
  if (slot != lastSlot_ || last_.color.empty()) {
    last_ = renderLocked();
    last_.timestamp = slot / options_.fps;
    lastSlot_ = slot;
  }
  return last_;
}

}  // namespace rkg::drivers::sim
