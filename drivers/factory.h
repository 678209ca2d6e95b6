// SPDX-License-Identifier: MIT
// Robot cells chosen at run time by name: the kinematic simulator, MuJoCo, the real Kortex arm.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "drivers/workcell.h"

namespace rkg::drivers {

struct WorkcellOptions {
  /// "kinematic", "mujoco" or "kortex"; empty: defaultDriver().
  std::string driver;
  /// Simulators: the scene file (drivers/README.md) and its randomisation seed (0: as written).
  std::string scene;
  unsigned seed = 0;
  /// Kortex: the arm's address (its factory default when empty).
  std::string address;
  safety::SafetyLimits safety = safety::SafetyLimits::gen3();
};

struct DriverInfo {
  std::string name;
  bool available = false;
  std::string note;  ///< what it is, or why it is not available in this build
};

/// Every driver name the factory knows, in this build.
std::vector<DriverInfo> driverInfos();
/// MuJoCo where it is built and works, else the kinematic simulator.
std::string defaultDriver();
/// Whether `name` can be opened in this build.
bool driverAvailable(const std::string& name);
/// One line for --help: the names, which are available, the default.
std::string driverHelp();

/// Opens a cell: the driver, its camera and clock, wrapped in the safety layer whose watch runs
/// on every simulator step (or from a monitor thread for a real arm). Throws DriverError
/// (Fault::InvalidCommand) for an unknown or unavailable driver, and what the driver throws.
std::unique_ptr<Workcell> openWorkcell(const WorkcellOptions& options);

/// The names of the objects a scene file defines (reads the file only: for choosing the scene
/// of a task, never for perception). Throws DriverError when the file cannot be read.
std::vector<std::string> sceneObjectNames(const std::string& path);

}  // namespace rkg::drivers
