// SPDX-License-Identifier: MIT
// One robot cell as the executor uses it: a driver behind the safety layer, an eye-in-hand
// camera and the clock they run on, whatever the driver (simulators or the real arm).
#pragma once

#include <string>

#include "drivers/camera.h"
#include "drivers/clock.h"
#include "drivers/robot_driver.h"
#include "drivers/safety/safety_driver.h"

namespace rkg::drivers {

/// What a simulator knows and a real cell does not. For checks and reports only (an
/// expectation met, what the gripper really holds); never for perception or control.
class SceneTruth {
 public:
  virtual ~SceneTruth() = default;
  /// The object held by the fingers, or empty.
  virtual std::string heldObject() const = 0;
  /// Whether `object` rests inside `container`.
  virtual bool isInside(const std::string& object, const std::string& container) const = 0;
  /// The container `object` rests in, or empty.
  virtual std::string containerOf(const std::string& object) const = 0;
};

/// Made by `openWorkcell` (drivers/factory.h). `robot()` is the safety layer around the driver.
class Workcell {
 public:
  virtual ~Workcell() = default;
  /// "kinematic", "mujoco" or "kortex".
  virtual const std::string& driverName() const = 0;
  /// The driver behind the safety layer: every command goes through the envelope.
  virtual safety::SafetyDriver& robot() = 0;
  virtual Camera& camera() = 0;
  /// The clock the driver runs on: virtual for simulators (time passes only when slept
  /// through), wall time for a real arm.
  virtual Clock& clock() = 0;
  virtual bool simulated() const = 0;
  /// Simulator steps so far (0 for a real arm).
  virtual long steps() const = 0;
  /// Ground truth, or null (a real arm).
  virtual const SceneTruth* truth() const = 0;
};

}  // namespace rkg::drivers
