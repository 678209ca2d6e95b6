// SPDX-License-Identifier: MIT
// The four constraint error functions against hand-computed values.
#include "executor/control/constraints.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rkg::executor::control {

TEST(Constraints, PointToPointIsTheDifference) {
  const auto e = pointToPointError({100, 200}, {130, 160});
  EXPECT_DOUBLE_EQ(e[0], 30);
  EXPECT_DOUBLE_EQ(e[1], -40);
}

TEST(Constraints, LineThroughIsNormalised) {
  // (0,0,1) x (10,0,1) = (0, 10, 0) -> (0, 1, 0): the line v = 0.
  const auto l = lineThrough({0, 0}, {10, 0});
  EXPECT_DOUBLE_EQ(l[0], 0);
  EXPECT_DOUBLE_EQ(l[1], 1);
  EXPECT_DOUBLE_EQ(l[2], 0);
  // (1,1,1) x (3,1,1) = (0, 2, -2) -> (0, 1, -1): the line v = 1.
  const auto m = lineThrough({1, 1}, {3, 1});
  EXPECT_DOUBLE_EQ(m[1], 1);
  EXPECT_DOUBLE_EQ(m[2], -1);
}

TEST(Constraints, PointToLineIsSignedPixelDistance) {
  EXPECT_DOUBLE_EQ(pointToLineError({5, 7}, {0, 0}, {10, 0}), 7);
  EXPECT_DOUBLE_EQ(pointToLineError({5, 7}, {10, 0}, {0, 0}), -7);  // orientation flips sign
  // Line through (0,0) and (10,10): l = (-10, 10, 0)/(10 sqrt 2); (10, 0) is -sqrt(50) away.
  EXPECT_NEAR(pointToLineError({10, 0}, {0, 0}, {10, 10}), -std::sqrt(50.0), 1e-12);
  EXPECT_NEAR(pointToLineError({3, 3}, {0, 0}, {10, 10}), 0, 1e-12);
  // A line not through the origin: v = 100 (p3 = (0,100), p4 = (50,100)); p1 at v = 130.
  EXPECT_NEAR(pointToLineError({20, 130}, {0, 100}, {50, 100}), 30, 1e-12);
}

TEST(Constraints, LineToLineProjectsBothPoints) {
  const auto e = lineToLineError({0, 3}, {10, -2}, {0, 0}, {10, 0});
  EXPECT_DOUBLE_EQ(e[0], 3);
  EXPECT_DOUBLE_EQ(e[1], -2);
}

TEST(Constraints, ParallelIsSineOfAngleBetweenLines) {
  EXPECT_NEAR(parallelError({0, 0}, {10, 0}, {0, 5}, {10, 5}), 0, 1e-12);
  EXPECT_NEAR(parallelError({0, 0}, {10, 0}, {7, 5}, {-3, 5}), 0, 1e-12);  // anti-parallel
  // l12 = (0,1,0), l34 = (-1,0,0): l12 x l34 = (0,0,1).
  EXPECT_NEAR(parallelError({0, 0}, {10, 0}, {0, 0}, {0, 10}), 1, 1e-12);
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  EXPECT_NEAR(std::abs(parallelError({0, 0}, {10, 0}, {40, 40}, {40 + 10 * c, 40 + 10 * s})), 0.5,
              1e-12);
}

TEST(Constraints, SpecsValidateTheirOperands) {
  EXPECT_NO_THROW(ConstraintSpec::make(ConstraintType::PointToPoint,
                                       Operand::point("gripper", "grasp_point"),
                                       Operand::point("pen", "centroid")));
  EXPECT_THROW(ConstraintSpec::make(ConstraintType::Parallel, Operand::point("a", "b"),
                                    Operand::line("c", "d")),
               std::invalid_argument);
  EXPECT_THROW(ConstraintSpec::make(ConstraintType::PointToLine, Operand::fixedPoint({1, 2}),
                                    Operand::fixedPoint({3, 4})),
               std::invalid_argument);
  const auto par = ConstraintSpec::make(ConstraintType::Parallel, Operand::line("gripper", "slot"),
                                        Operand::line("pen", "axis"));
  EXPECT_DOUBLE_EQ(par.weight, 100);
  EXPECT_EQ(par.describe(), "par(gripper.slot, pen.axis)");
  EXPECT_EQ(constraintRows(ConstraintType::PointToPoint), 2);
  EXPECT_EQ(constraintRows(ConstraintType::PointToLine), 1);
  EXPECT_EQ(constraintRows(ConstraintType::LineToLine), 2);
  EXPECT_EQ(constraintRows(ConstraintType::Parallel), 1);
  EXPECT_EQ(parseConstraintType("l2l"), ConstraintType::LineToLine);
  EXPECT_FALSE(parseConstraintType("p2x").has_value());
}

}  // namespace rkg::executor::control
