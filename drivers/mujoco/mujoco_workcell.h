// SPDX-License-Identifier: MIT
// The MuJoCo simulator as a Workcell: a MujocoWorld with its arm behind the safety layer.
#pragma once

#include <memory>
#include <string>

#include "drivers/mujoco/mujoco_world.h"
#include "drivers/workcell.h"

namespace rkg::drivers::mujoco {

/// What `openWorkcell({.driver = "mujoco"})` makes. The safety layer watches every physics
/// step; the truth (held object, containment) is read from contacts and object poses.
class MujocoWorkcell final : public Workcell, private SceneTruth {
 public:
  /// Throws sim::SceneError for a bad scene, DriverError when MuJoCo or EGL fail.
  MujocoWorkcell(const std::string& scenePath, unsigned seed, const safety::SafetyLimits& limits,
                 const WorldOptions& options = {});
  ~MujocoWorkcell() override;
  MujocoWorkcell(const MujocoWorkcell&) = delete;
  MujocoWorkcell& operator=(const MujocoWorkcell&) = delete;

  const std::string& driverName() const override { return name_; }
  safety::SafetyDriver& robot() override { return *safety_; }
  Camera& camera() override { return world_->camera(); }
  Clock& clock() override { return world_->clock(); }
  bool simulated() const override { return true; }
  long steps() const override { return static_cast<long>(world_->clock().ticks()); }
  const SceneTruth* truth() const override { return this; }

  MujocoWorld& world() { return *world_; }

 private:
  std::string heldObject() const override;
  bool isInside(const std::string& object, const std::string& container) const override;
  std::string containerOf(const std::string& object) const override;

  std::string name_ = "mujoco";
  std::unique_ptr<MujocoWorld> world_;
  std::unique_ptr<safety::SafetyDriver> safety_;
  int stepper_ = -1;
};

/// Empty when MuJoCo can run here with its camera (an offscreen EGL context can be made, checked
/// once per process), else why not: for choosing the default driver.
std::string unavailableReason();

}  // namespace rkg::drivers::mujoco
