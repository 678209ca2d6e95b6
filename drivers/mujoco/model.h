// SPDX-License-Identifier: MIT
// The MJCF model of the workcell, written by rkg: the Kinova Gen3 from its published DH table,
// a two-finger gripper with actuated, contacting fingers, the table and a scene's objects.
#pragma once

#include <array>
#include <string>

#include <Eigen/Geometry>

#include "drivers/sim/scene.h"

namespace rkg::drivers::mujoco {

/// What the model needs to know besides the scene: physics step, camera, randomisation.
struct ModelOptions {
  double timestep = 0.002;  ///< s of physics per step
  /// Camera pose in the tool (TCP) frame, OpenCV convention (z forward, y down).
  Eigen::Isometry3d cameraMount = Eigen::Isometry3d::Identity();
  double cameraFovyDeg = 63.0;  ///< vertical field of view of the rendered image
  int renderWidth = 640, renderHeight = 480;
  int shadowSize = 1024;  ///< shadow map resolution, 0: no shadows
  /// Object colour randomisation (0: colours as in the scene file).
  unsigned seed = 0;
  double hueJitterDeg = 8;         ///< keeps the colour within its name (red stays red)
  double saturationJitter = 0.12;  ///< fraction
  double valueJitter = 0.12;       ///< fraction
};

/// Names the model gives to what the drivers address.
struct ModelNames {
  static std::string arm(int joint) { return "gen3_joint" + std::to_string(joint + 1); }
  static constexpr const char* kTcpSite = "gen3_tcp";
  static constexpr const char* kFlangeBody = "gen3_flange";
  static constexpr const char* kLeftFinger = "finger_left";
  static constexpr const char* kRightFinger = "finger_right";
  static constexpr const char* kLeftPad = "pad_left";
  static constexpr const char* kRightPad = "pad_right";
  static constexpr const char* kTable = "table";
  static constexpr const char* kCamera = "wrist_camera";
  static constexpr const char* kKeyLight = "key_light";
  /// The body of a scene object.
  static std::string object(const std::string& name) { return "obj_" + name; }
  /// The slide joint of an object on a prismatic joint (the drawer).
  static std::string slide(const std::string& name) { return "slide_" + name; }
};

/// The Gen3's gripper: geometry shared with the kinematic simulator's `GripperGeometry`.
struct GripperModel {
  double stroke = 0.085;  ///< m, opening at position 0
  double speed = 0.10;    ///< m/s of opening change
  double padHalfLength = 0.010;
  double padHalfWidth = 0.011;
  double fingerThickness = 0.009;
  double fingerLength = 0.065;
  double force = 40;      ///< N per finger, the force limit of each finger's servo
  double friction = 1.2;  ///< pads' sliding friction
};

/// Link masses (kg) of the Gen3 (Kinova user guide, rounded); joint torque limits (N m).
struct ArmModel {
  std::array<double, 7> linkMass{1.377, 1.164, 1.164, 0.930, 0.678, 0.678, 0.500};
  double baseMass = 1.697;
  std::array<double, 7> torqueLimit{39, 39, 39, 39, 9, 9, 9};
  std::array<double, 7> armature{0.3, 0.3, 0.3, 0.3, 0.1, 0.1, 0.1};  ///< reflected rotor inertia
  double gripperMass = 0.925;
};

/// The MJCF document of the workcell: the arm with gripper and camera, the table, and every
/// object of `scene` at its pose there. `sceneJson` is the text `scene` was parsed from (its
/// parts' shapes, sizes and colours); objects are matched by order. Throws sim::SceneError.
std::string buildMjcf(const std::string& sceneJson, const sim::Scene& scene,
                      const ModelOptions& options = {}, const GripperModel& gripper = {},
                      const ArmModel& arm = {});

/// The MJCF of the arm and gripper alone on the table (no objects).
std::string buildArmMjcf(const ModelOptions& options = {});

/// Density (kg/m^3) and sliding friction the model gives an object of `kind` (free text,
/// e.g. "apple", "drink_can"); unknown kinds get 600 kg/m^3 and 0.8.
std::pair<double, double> materialOf(const std::string& kind);

}  // namespace rkg::drivers::mujoco
