// SPDX-License-Identifier: MIT
// Image features as the constraints use them: pixel points, lines through two points, and the
// names by which a constraint refers to an object's feature.
#pragma once

#include <string>

namespace rkg::executor::perception {

/// A point in pixels (u right, v down).
struct Point2 {
  double u = 0, v = 0;
};

/// A line through two ordered points; the order is kept stable from frame to frame so that
/// signed errors keep their sign.
struct Line2 {
  Point2 a, b;
};

/// Names a feature of a tracked object, e.g. {"pen", "axis"} or {"gripper", "grasp_point"}.
///
/// Object points: `centroid`, `center` (fitted to the unoccluded outline, for containers),
/// `end_a`, `end_b` (extremities along the principal axis).
/// Object lines: `axis` (end_a to end_b), `long_axis` and `short_axis` (of the minimum-area
/// rectangle, through its centre).
/// Gripper (object name `gripper`) points: `left_tip`, `right_tip`, `grasp_point` (between the
/// tips); lines: `finger_line` (left to right tip), `slot` (through the grasp point, across the
/// finger line: where an elongated object must lie to be grasped).
struct FeatureRef {
  std::string object;
  std::string feature;
};

inline constexpr const char* kGripper = "gripper";

}  // namespace rkg::executor::perception
