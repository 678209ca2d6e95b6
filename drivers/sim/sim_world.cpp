// SPDX-License-Identifier: MIT
// Assembles a simulated workcell from a scene.
#include "drivers/sim/sim_world.h"

namespace rkg::drivers::sim {

SimWorld::SimWorld(Scene scene, const WorldOptions& options) : scene_(std::move(scene)) {
  if (options.seed != 0) scene_.randomize(options.seed);
  CameraOptions cam = options.camera;
  if (options.seed != 0) cam.render.seed = options.seed;
  arm_ = std::make_unique<SimArm>(clock_, scene_, options.arm);
  Gen3Kinematics::Vector7 q = Gen3Kinematics::homeJoints();
  if (scene_.start.joints) q = *scene_.start.joints;
  if (scene_.start.toolPose) {
    const auto solved = arm_->kinematics().inverse(*scene_.start.toolPose, q);
    if (!solved) throw SceneError(scene_.name + ": the robot's start tool pose is unreachable");
    q = *solved;
  }
  arm_->resetJoints(q);
  camera_ = std::make_unique<SimCamera>(clock_, scene_, *arm_, cam);
}

std::unique_ptr<SimWorld> SimWorld::fromFile(const std::string& path, const WorldOptions& options) {
  return std::make_unique<SimWorld>(Scene::load(path), options);
}

}  // namespace rkg::drivers::sim
