// SPDX-License-Identifier: MIT
// The kinematic simulator behind the Workcell interface; the safety layer watches every step.
#include "drivers/sim/sim_workcell.h"

namespace rkg::drivers::sim {

KinematicWorkcell::KinematicWorkcell(const std::string& scenePath, unsigned seed,
                                     const safety::SafetyLimits& limits) {
  WorldOptions wo;
  wo.seed = seed;
  world_ = SimWorld::fromFile(scenePath, wo);
  safety_ = std::make_unique<safety::SafetyDriver>(world_->arm(), world_->clock(), limits);
  // Registered after the arm: each step integrates the arm, then the envelope looks at it.
  stepper_ = world_->clock().addStepper([this](double) { safety_->watch(); });
}

KinematicWorkcell::~KinematicWorkcell() { world_->clock().removeStepper(stepper_); }

std::string KinematicWorkcell::heldObject() const { return world_->arm().heldObject(); }

bool KinematicWorkcell::isInside(const std::string& object, const std::string& container) const {
  const std::lock_guard lock(world_->arm().stateMutex());  // the arm moves the scene
  return world_->scene().isInside(object, container);
}

std::string KinematicWorkcell::containerOf(const std::string& object) const {
  const std::lock_guard lock(world_->arm().stateMutex());
  return world_->scene().containerOf(object);
}

}  // namespace rkg::drivers::sim
