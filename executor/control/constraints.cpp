// SPDX-License-Identifier: MIT
// Geometric constraint error functions (p2p, p2l, l2l, par) and their specifications.
#include "executor/control/constraints.h"

#include <cmath>
#include <stdexcept>

namespace rkg::executor::control {

const char* constraintName(ConstraintType t) {
  switch (t) {
    case ConstraintType::PointToPoint:
      return "p2p";
    case ConstraintType::PointToLine:
      return "p2l";
    case ConstraintType::LineToLine:
      return "l2l";
    case ConstraintType::Parallel:
      return "par";
  }
  return "?";
}

std::optional<ConstraintType> parseConstraintType(std::string_view n) {
  if (n == "p2p") return ConstraintType::PointToPoint;
  if (n == "p2l") return ConstraintType::PointToLine;
  if (n == "l2l") return ConstraintType::LineToLine;
  if (n == "par") return ConstraintType::Parallel;
  return std::nullopt;
}

int constraintRows(ConstraintType t) {
  return t == ConstraintType::PointToPoint || t == ConstraintType::LineToLine ? 2 : 1;
}

namespace {
using Vec3 = std::array<double, 3>;
Vec3 homogeneous(const Point2& p) { return {p.u, p.v, 1.0}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
}  // namespace

std::array<double, 3> lineThrough(const Point2& a, const Point2& b) {
  Vec3 l = cross(homogeneous(a), homogeneous(b));
  const double n = std::hypot(l[0], l[1]);
  if (n < 1e-12) return {0, 0, 0};  // coincident points: no line
  for (double& x : l) x /= n;
  return l;
}

std::array<double, 2> pointToPointError(const Point2& p1, const Point2& p2) {
  return {p2.u - p1.u, p2.v - p1.v};
}

double pointToLineError(const Point2& p1, const Point2& p3, const Point2& p4) {
  return dot(homogeneous(p1), lineThrough(p3, p4));
}

std::array<double, 2> lineToLineError(const Point2& p1, const Point2& p2, const Point2& p3,
                                      const Point2& p4) {
  const Vec3 l = lineThrough(p3, p4);
  return {dot(homogeneous(p1), l), dot(homogeneous(p2), l)};
}

double parallelError(const Point2& p1, const Point2& p2, const Point2& p3, const Point2& p4) {
  return cross(lineThrough(p1, p2), lineThrough(p3, p4))[2];
}

Operand Operand::point(std::string object, std::string feature) {
  Operand o;
  o.feature = perception::FeatureRef{std::move(object), std::move(feature)};
  return o;
}

Operand Operand::line(std::string object, std::string feature) {
  Operand o = point(std::move(object), std::move(feature));
  o.isLine = true;
  return o;
}

Operand Operand::fixedPoint(Point2 p) {
  Operand o;
  o.pixels = {p};
  return o;
}

Operand Operand::fixedLine(Point2 a, Point2 b) {
  Operand o;
  o.isLine = true;
  o.pixels = {a, b};
  return o;
}

std::string Operand::describe() const {
  if (feature) return feature->object + "." + feature->feature;
  std::string s = "[";
  for (size_t i = 0; i < pixels.size(); ++i)
    s += (i ? ", (" : "(") + std::to_string(pixels[i].u) + ", " + std::to_string(pixels[i].v) + ")";
  return s + "]";
}

ConstraintSpec ConstraintSpec::make(ConstraintType type, Operand first, Operand second) {
  ConstraintSpec c;
  c.type = type;
  c.first = std::move(first);
  c.second = std::move(second);
  c.weight = type == ConstraintType::Parallel ? 100.0 : 1.0;
  c.validate();
  return c;
}

void ConstraintSpec::validate() const {
  const bool wantFirstLine = type == ConstraintType::LineToLine || type == ConstraintType::Parallel;
  const bool wantSecondLine = type != ConstraintType::PointToPoint;
  for (const Operand* o : {&first, &second}) {
    if (!o->feature && o->pixels.size() != (o->isLine ? 2u : 1u))
      throw std::invalid_argument(std::string(constraintName(type)) + ": operand " + o->describe() +
                                  " needs " + (o->isLine ? "2 pixels" : "1 pixel"));
  }
  if (first.isLine != wantFirstLine || second.isLine != wantSecondLine)
    throw std::invalid_argument(std::string(constraintName(type)) + " takes (" +
                                (wantFirstLine ? "line" : "point") + ", " +
                                (wantSecondLine ? "line" : "point") + ")");
  if (!(weight > 0)) throw std::invalid_argument("constraint weight must be positive");
}

std::string ConstraintSpec::describe() const {
  return std::string(constraintName(type)) + "(" + first.describe() + ", " + second.describe() +
         ")";
}

}  // namespace rkg::executor::control
