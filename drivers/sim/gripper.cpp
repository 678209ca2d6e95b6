// SPDX-License-Identifier: MIT
// Parallel-gripper geometry and the test of whether the fingers close on an object.
#include "drivers/sim/gripper.h"

#include <algorithm>

namespace rkg::drivers::sim {

Mesh GripperGeometry::mesh(double opening) const {
  Mesh m;
  const std::uint8_t finger[3] = {48, 48, 52};
  const std::uint8_t palm[3] = {38, 36, 36};
  const double t = fingerThickness;
  Mesh f = makeBox({t, 2 * padHalfWidth, fingerLength}, 1);
  f.paint(finger, 0.04, 7);
  const double zc = padHalfLength - fingerLength / 2;  // pad tip at +padHalfLength
  for (int side : {-1, 1}) {
    Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
    at.translation() = Eigen::Vector3d(side * (opening / 2 + t / 2), 0, zc);
    m.append(f, at);
  }
  Mesh p = makeBox({stroke + 2 * t + 0.01, 0.03, 0.04}, 1);
  p.paint(palm, 0.04, 9);
  Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
  at.translation() = Eigen::Vector3d(0, 0, padHalfLength - fingerLength - 0.02);
  m.append(p, at);
  return m;
}

std::optional<GripperGeometry::Contact> GripperGeometry::enclose(
    const Mesh& graspMesh, const Eigen::Isometry3d& objectInTool, double opening) const {
  if (graspMesh.vertices.empty()) return std::nullopt;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& v : graspMesh.vertices) {
    const Eigen::Vector3d p = objectInTool * v;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double half = opening / 2 + 1e-3;
  const bool betweenFingers = lo.x() > -half && hi.x() < half;
  const bool overlapsPadsZ = lo.z() < padHalfLength && hi.z() > -padHalfLength;
  const double cy = (lo.y() + hi.y()) / 2;
  const bool overlapsPadsY = lo.y() < padHalfWidth && hi.y() > -padHalfWidth &&
                             std::abs(cy) < padHalfWidth + 0.25 * (hi.y() - lo.y());
  if (!betweenFingers || !overlapsPadsZ || !overlapsPadsY) return std::nullopt;
  return Contact{hi.x() - lo.x(), (lo.x() + hi.x()) / 2};
}

}  // namespace rkg::drivers::sim
