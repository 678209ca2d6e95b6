// SPDX-License-Identifier: MIT
// The kinematic simulator as a Workcell: a SimWorld with its arm behind the safety layer.
#pragma once

#include <memory>
#include <string>

#include "drivers/sim/sim_world.h"
#include "drivers/workcell.h"

namespace rkg::drivers::sim {

/// What `openWorkcell({.driver = "kinematic"})` makes. Tests reach the simulator through
/// `world()` (e.g. to move an object); the executor sees only the Workcell interface.
class KinematicWorkcell final : public Workcell, private SceneTruth {
 public:
  KinematicWorkcell(const std::string& scenePath, unsigned seed,
                    const safety::SafetyLimits& limits);
  ~KinematicWorkcell() override;
  KinematicWorkcell(const KinematicWorkcell&) = delete;
  KinematicWorkcell& operator=(const KinematicWorkcell&) = delete;

  const std::string& driverName() const override { return name_; }
  safety::SafetyDriver& robot() override { return *safety_; }
  Camera& camera() override { return world_->camera(); }
  Clock& clock() override { return world_->clock(); }
  bool simulated() const override { return true; }
  long steps() const override { return static_cast<long>(world_->clock().ticks()); }
  const SceneTruth* truth() const override { return this; }

  SimWorld& world() { return *world_; }

 private:
  std::string heldObject() const override;
  bool isInside(const std::string& object, const std::string& container) const override;
  std::string containerOf(const std::string& object) const override;

  std::string name_ = "kinematic";
  std::unique_ptr<SimWorld> world_;
  std::unique_ptr<safety::SafetyDriver> safety_;
  int stepper_ = -1;
};

}  // namespace rkg::drivers::sim
