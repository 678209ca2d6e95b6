// SPDX-License-Identifier: MIT
// Polygon meshes of the simulator's primitive shapes, in the owning object's frame.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rkg::drivers::sim {

/// A convex planar polygon with its outward normal and a fixed per-face brightness factor that
/// gives surfaces texture.
struct Face {
  std::vector<int> vertices;  ///< counter-clockwise seen from outside
  Eigen::Vector3d normal;
  float brightness = 1.0f;
  std::uint8_t color[3] = {128, 128, 128};  ///< BGR
};

struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Face> faces;

  /// Appends `other` transformed by `pose`.
  void append(const Mesh& other, const Eigen::Isometry3d& pose);
  /// Sets every face's colour (BGR) and jitters its brightness by up to ±`texture`,
  /// deterministically from `seed`; `checker` > 0 alternates bands (woven look).
  void paint(const std::uint8_t bgr[3], double texture, unsigned seed, double checker = 0);
};

/// Shapes, all centred on the origin unless said otherwise.
Mesh makeBox(const Eigen::Vector3d& size, int subdivisions = 1);
Mesh makeEllipsoid(const Eigen::Vector3d& radii, int slices = 18, int stacks = 10);
/// A closed cylinder along local z, from -length/2 to +length/2.
Mesh makeCylinder(double radius, double length, int segments = 20, int lengthSteps = 1);
/// An open-topped vessel standing on z = 0: outer and inner walls, rim, floor (bowl, mug,
/// basket). `bottomRadius` < `topRadius` gives a flared bowl.
Mesh makeOpenCylinder(double topRadius, double bottomRadius, double height, double wall,
                      int segments = 28);
/// An open-topped box standing on z = 0 (box, drawer tray).
Mesh makeOpenBox(const Eigen::Vector3d& size, double wall, int subdivisions = 3);

}  // namespace rkg::drivers::sim
