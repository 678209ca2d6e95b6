// SPDX-License-Identifier: MIT
// The four geometric constraints of uncalibrated visual servoing as image error functions, in
// homogeneous pixel coordinates (p~ = (u, v, 1), l_ij = p~_i x p~_j, lines normalised).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "executor/perception/features.h"

namespace rkg::executor::control {

using perception::Line2;
using perception::Point2;

enum class ConstraintType { PointToPoint, PointToLine, LineToLine, Parallel };

/// "p2p", "p2l", "l2l", "par".
const char* constraintName(ConstraintType t);
std::optional<ConstraintType> parseConstraintType(std::string_view name);
/// Rows each constraint adds to the stacked error: 2, 1, 2, 1.
int constraintRows(ConstraintType t);

/// The line through a and b as (a, b, c) with a^2 + b^2 = 1, so p~ . l is a distance in pixels.
std::array<double, 3> lineThrough(const Point2& a, const Point2& b);

/// p2p: e = p2 - p1 (2 rows).
std::array<double, 2> pointToPointError(const Point2& p1, const Point2& p2);
/// p2l: e = p~1 . l34 (1 row, signed distance of p1 from the line through p3 and p4).
double pointToLineError(const Point2& p1, const Point2& p3, const Point2& p4);
/// l2l: e = [p~1 . l34, p~2 . l34] (2 rows: both points of line 12 onto line 34).
std::array<double, 2> lineToLineError(const Point2& p1, const Point2& p2, const Point2& p3,
                                      const Point2& p4);
/// par: e = (l12 x l34)_3, the third homogeneous coordinate of the lines' intersection: zero
/// when they are parallel; with normalised lines it is the sine of the angle between them.
double parallelError(const Point2& p1, const Point2& p2, const Point2& p3, const Point2& p4);

/// One operand of a constraint: a perceived point or line feature, or fixed pixels.
struct Operand {
  bool isLine = false;
  std::optional<perception::FeatureRef> feature;
  std::vector<Point2> pixels;  ///< 1 (point) or 2 (line) pixels when not perceived

  static Operand point(std::string object, std::string feature);
  static Operand line(std::string object, std::string feature);
  static Operand fixedPoint(Point2 p);
  static Operand fixedLine(Point2 a, Point2 b);
  std::string describe() const;
};

/// A constraint between two operands: p2p (point, point), p2l (point, line), l2l (line, line),
/// par (line, line). `weight` scales its rows in the stacked error; par rows are sines, so
/// their default weight of 100 makes one degree about 1.7 "pixels".
struct ConstraintSpec {
  ConstraintType type = ConstraintType::PointToPoint;
  Operand first, second;
  double weight = 1.0;
  double tolerance = 0;  ///< per-row tolerance in weighted units; 0: the controller's

  static ConstraintSpec make(ConstraintType type, Operand first, Operand second);
  /// Throws std::invalid_argument when the operands do not fit the type.
  void validate() const;
  std::string describe() const;
};

}  // namespace rkg::executor::control
