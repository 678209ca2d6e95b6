// SPDX-License-Identifier: MIT
// The simulator's world: a table and rigid everyday objects, with containers, a drawer on a
// prismatic joint, and the bookkeeping of what rests inside what. Loaded from JSON scene files.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "drivers/sim/mesh.h"

namespace rkg::drivers::sim {

/// The free space inside an open vessel, in the object's frame (standing on z = 0).
struct Interior {
  bool round = true;
  double radius = 0;               ///< round vessels: inner radius at the rim
  Eigen::Vector2d halfSize{0, 0};  ///< boxes: inner half extents in x and y
  double floor = 0;                ///< height of the inner floor
  double height = 0;               ///< height of the rim
};

/// A prismatic joint: the object slides along `axis` (world frame) from its closed pose.
struct PrismaticJoint {
  Eigen::Vector3d axis{1, 0, 0};
  double position = 0;
  double limit = 0.2;
  Eigen::Isometry3d closedPose = Eigen::Isometry3d::Identity();
};

struct SceneObject {
  std::string name;
  std::string kind;  ///< e.g. "apple", "pen", "bowl" (free text)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Mesh mesh;       ///< all parts, object frame, painted
  Mesh graspMesh;  ///< the part the fingers close on (all parts unless said otherwise)
  std::uint8_t mainColor[3] = {128, 128, 128};  ///< BGR of the first part: its appearance
  bool graspable = false;
  bool fixed = false;  ///< never moves (cabinet)
  std::optional<Interior> interior;
  std::optional<PrismaticJoint> joint;
  std::string restingIn;  ///< container the object lies in, moves with it
  Eigen::Isometry3d poseInContainer = Eigen::Isometry3d::Identity();
  double jitterPosition = 0;  ///< m: seeded randomisation range of x and y (see Scene::randomize)
  double jitterYaw = 0;       ///< rad

  /// World-frame axis-aligned bounds of the mesh (min, max).
  std::pair<Eigen::Vector3d, Eigen::Vector3d> bounds() const;
};

/// A scene parse failure, with the offending file or field.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where the robot starts: joint angles, or a tool pose reached from Kinova's home pose.
struct RobotStart {
  std::optional<Eigen::Matrix<double, 7, 1>> joints;
  std::optional<Eigen::Isometry3d> toolPose;
};

class Scene {
 public:
  /// Parses a scene document (format in drivers/README.md). Throws SceneError.
  static Scene fromJson(const std::string& text);
  static Scene load(const std::string& path);

  std::string name;
  Eigen::Vector2d tableCenter{0.5, 0};
  Eigen::Vector2d tableSize{1.6, 1.4};
  std::uint8_t tableColor[3] = {170, 180, 188};  ///< BGR
  std::uint8_t floorColor[3] = {120, 125, 130};
  RobotStart start;
  std::vector<SceneObject> objects;

  SceneObject* find(const std::string& name);
  const SceneObject* find(const std::string& name) const;
  /// Throws SceneError when there is no such object.
  SceneObject& at(const std::string& name);

  /// True when `object`'s centre lies in `container`'s interior (inside its rim).
  bool isInside(const std::string& object, const std::string& container) const;
  /// The container holding `object`, or empty.
  std::string containerOf(const std::string& object) const;

  /// Lets a released object drop straight down onto the table, or the floor of the container
  /// under its centre, and records it as resting there.
  void settle(SceneObject& object);
  /// Moves an object on a prismatic joint and everything resting in it.
  void setJointPosition(SceneObject& object, double position);
  /// Re-poses everything resting in `container` after the container moved.
  void carryContents(const SceneObject& container);
  /// Shifts and turns each object within its jitter ranges, reproducibly from `seed`.
  void randomize(unsigned seed);
};

}  // namespace rkg::drivers::sim
