// SPDX-License-Identifier: MIT
// The MuJoCo simulator behind the Workcell interface; the safety layer watches every step.
#include "drivers/mujoco/mujoco_workcell.h"

#include <mutex>

#include "drivers/mujoco/detail/egl_context.h"

namespace rkg::drivers::mujoco {

MujocoWorkcell::MujocoWorkcell(const std::string& scenePath, unsigned seed,
                               const safety::SafetyLimits& limits, const WorldOptions& options) {
  WorldOptions wo = options;
  wo.seed = seed;
  world_ = MujocoWorld::fromFile(scenePath, wo);
  safety_ = std::make_unique<safety::SafetyDriver>(world_->arm(), world_->clock(), limits);
  // Registered after the world's physics stepper: each step moves the arm, then the envelope
  // looks at it.
  stepper_ = world_->clock().addStepper([this](double) { safety_->watch(); });
}

MujocoWorkcell::~MujocoWorkcell() { world_->clock().removeStepper(stepper_); }

std::string MujocoWorkcell::heldObject() const { return world_->arm().heldObject(); }

bool MujocoWorkcell::isInside(const std::string& object, const std::string& container) const {
  return world_->isInside(object, container);
}

std::string MujocoWorkcell::containerOf(const std::string& object) const {
  return world_->containerOf(object);
}

std::string unavailableReason() {
  static std::once_flag once;
  static std::string reason;
  std::call_once(once, [] {
    try {
      detail::EglContext probe;
    } catch (const std::exception& e) {
      reason = std::string("no offscreen OpenGL context: ") + e.what();
    }
  });
  return reason;
}

}  // namespace rkg::drivers::mujoco
