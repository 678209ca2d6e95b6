// SPDX-License-Identifier: MIT
// A Robotiq-2F-85-like parallel gripper: geometry in the tool frame, enclosure test, mesh.
#pragma once

#include <optional>

#include "drivers/sim/mesh.h"

namespace rkg::drivers::sim {

/// The fingers close along the tool x axis, symmetrically about the tool centre point (TCP),
/// which sits at the centre of the finger pads; the tool z axis points out of the gripper.
struct GripperGeometry {
  double stroke = 0.085;         ///< m, opening at position 0
  double speed = 0.10;           ///< m/s of opening change
  double padHalfLength = 0.010;  ///< pads span TCP z in [-padHalfLength, +padHalfLength]
  double padHalfWidth = 0.011;   ///< pads span TCP y in [-padHalfWidth, +padHalfWidth]
  double fingerThickness = 0.009;
  double fingerLength = 0.065;  ///< from the pad tip back towards the palm

  double opening(double position) const { return stroke * (1.0 - position); }
  double position(double opening) const { return 1.0 - opening / stroke; }
  /// Fingers and palm in the TCP frame at `opening`, dark grey.
  Mesh mesh(double opening) const;

  /// When the object whose grasp mesh is `graspMesh` (at `objectInTool`, the object's pose in
  /// the TCP frame) lies between fingers open to `opening`, the width the fingers stop at and
  /// the object's offset along x from the TCP; otherwise nothing.
  struct Contact {
    double width;
    double offsetX;
  };
  std::optional<Contact> enclose(const Mesh& graspMesh, const Eigen::Isometry3d& objectInTool,
                                 double opening) const;
};

}  // namespace rkg::drivers::sim
