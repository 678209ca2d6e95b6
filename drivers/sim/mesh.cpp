// SPDX-License-Identifier: MIT
// Mesh generators for boxes, ellipsoids, cylinders and open vessels.
#include "drivers/sim/mesh.h"

#include <cmath>
#include <numbers>
#include <random>

namespace rkg::drivers::sim {

namespace {
constexpr double kPi = std::numbers::pi;

void addFace(Mesh& m, std::vector<int> idx) {
  Face f;
  const Eigen::Vector3d& a = m.vertices[idx[0]];
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  // Newell's method: robust for any planar polygon.
  for (size_t i = 0; i < idx.size(); ++i) {
    const Eigen::Vector3d& p = m.vertices[idx[i]];
    const Eigen::Vector3d& q = m.vertices[idx[(i + 1) % idx.size()]];
    n.x() += (p.y() - q.y()) * (p.z() + q.z());
    n.y() += (p.z() - q.z()) * (p.x() + q.x());
    n.z() += (p.x() - q.x()) * (p.y() + q.y());
  }
  (void)a;
  if (n.norm() < 1e-15) return;  // degenerate (pole of a sphere)
  f.normal = n.normalized();
  f.vertices = std::move(idx);
  m.faces.push_back(std::move(f));
}

int addVertex(Mesh& m, const Eigen::Vector3d& v) {
  m.vertices.push_back(v);
  return static_cast<int>(m.vertices.size()) - 1;
}

/// A grid-subdivided rectangle: origin + s*u + t*v for s, t in [0, 1]; normal u x v.
void addQuadGrid(Mesh& m, const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                 const Eigen::Vector3d& v, int nu, int nv) {
  const int base = static_cast<int>(m.vertices.size());
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i)
      addVertex(m, origin + u * (double(i) / nu) + v * (double(j) / nv));
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = base + j * (nu + 1) + i;
      addFace(m, {a, a + 1, a + nu + 2, a + nu + 1});
    }
}

/// A ring of quads between two circles (radius r0 at z0, r1 at z1); outward or inward normals.
void addWall(Mesh& m, double r0, double z0, double r1, double z1, int segments, bool inward) {
  const int base = static_cast<int>(m.vertices.size());
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * kPi * i / segments;
    addVertex(m, {r0 * std::cos(a), r0 * std::sin(a), z0});
    addVertex(m, {r1 * std::cos(a), r1 * std::sin(a), z1});
  }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    const int a0 = base + 2 * i, a1 = base + 2 * i + 1, b0 = base + 2 * j, b1 = base + 2 * j + 1;
    if (inward)
      addFace(m, {a0, a1, b1, b0});
    else
      addFace(m, {a0, b0, b1, a1});
  }
}

/// A disc at height z facing +z (up) or -z.
void addDisc(Mesh& m, double r, double z, int segments, bool up) {
  std::vector<int> idx;
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * kPi * (up ? i : segments - i) / segments;
    idx.push_back(addVertex(m, {r * std::cos(a), r * std::sin(a), z}));
  }
  addFace(m, std::move(idx));
}
}  // namespace

void Mesh::append(const Mesh& other, const Eigen::Isometry3d& pose) {
  const int base = static_cast<int>(vertices.size());
  for (const auto& v : other.vertices) vertices.push_back(pose * v);
  for (Face f : other.faces) {
    for (int& i : f.vertices) i += base;
    f.normal = pose.linear() * f.normal;
    faces.push_back(std::move(f));
  }
}

void Mesh::paint(const std::uint8_t bgr[3], double texture, unsigned seed, double checker) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-texture, texture);
  for (size_t i = 0; i < faces.size(); ++i) {
    Face& f = faces[i];
    for (int c = 0; c < 3; ++c) f.color[c] = bgr[c];
    double b = 1.0 + jitter(rng);
    if (checker > 0 && (i % 2 == 0)) b -= checker;
    f.brightness = static_cast<float>(b);
  }
}

Mesh makeBox(const Eigen::Vector3d& size, int n) {
  Mesh m;
  const Eigen::Vector3d h = size / 2;
  const Eigen::Vector3d ex(size.x(), 0, 0), ey(0, size.y(), 0), ez(0, 0, size.z());
  addQuadGrid(m, {-h.x(), -h.y(), h.z()}, ex, ey, n, n);   // top
  addQuadGrid(m, {-h.x(), h.y(), -h.z()}, ex, -ey, n, n);  // bottom
  addQuadGrid(m, {h.x(), -h.y(), -h.z()}, ey, ez, n, n);   // +x
  addQuadGrid(m, {-h.x(), h.y(), -h.z()}, -ey, ez, n, n);  // -x
  addQuadGrid(m, {h.x(), h.y(), -h.z()}, -ex, ez, n, n);   // +y
  addQuadGrid(m, {-h.x(), -h.y(), -h.z()}, ex, ez, n, n);  // -y
  return m;
}

Mesh makeEllipsoid(const Eigen::Vector3d& r, int slices, int stacks) {
  Mesh m;
  for (int j = 0; j <= stacks; ++j) {
    const double phi = kPi * j / stacks;  // from the north pole
    for (int i = 0; i < slices; ++i) {
      const double th = 2 * kPi * i / slices;
      addVertex(m, {r.x() * std::sin(phi) * std::cos(th), r.y() * std::sin(phi) * std::sin(th),
                    r.z() * std::cos(phi)});
    }
  }
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const int i1 = (i + 1) % slices;
      const int a = j * slices + i, b = j * slices + i1, c = (j + 1) * slices + i1,
                d = (j + 1) * slices + i;
      if (j == 0)
        addFace(m, {a, d, c});
      else if (j == stacks - 1)
        addFace(m, {a, d, b});
      else
        addFace(m, {a, d, c, b});
    }
  return m;
}

Mesh makeCylinder(double radius, double length, int segments, int lengthSteps) {
  Mesh m;
  const double z0 = -length / 2;
  for (int s = 0; s < lengthSteps; ++s)
    addWall(m, radius, z0 + length * s / lengthSteps, radius, z0 + length * (s + 1) / lengthSteps,
            segments, false);
  addDisc(m, radius, length / 2, segments, true);
  addDisc(m, radius, -length / 2, segments, false);
  return m;
}

Mesh makeOpenCylinder(double top, double bottom, double height, double wall, int segments) {
  Mesh m;
  addWall(m, bottom, 0, top, height, segments, false);
  addWall(m, bottom - wall, wall, top - wall, height, segments, true);
  // Rim: a ring of quads facing up.
  const int base = static_cast<int>(m.vertices.size());
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * kPi * i / segments;
    addVertex(m, {top * std::cos(a), top * std::sin(a), height});
    addVertex(m, {(top - wall) * std::cos(a), (top - wall) * std::sin(a), height});
  }
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    addFace(m, {base + 2 * i, base + 2 * j, base + 2 * j + 1, base + 2 * i + 1});
  }
  addDisc(m, bottom - wall, wall, segments, true);
  addDisc(m, bottom, 0, segments, false);
  return m;
}

Mesh makeOpenBox(const Eigen::Vector3d& s, double wall, int n) {
  Mesh m;
  const double hx = s.x() / 2, hy = s.y() / 2, h = s.z();
  const double ix = hx - wall, iy = hy - wall;
  // Outer walls and bottom.
  addQuadGrid(m, {hx, -hy, 0}, {0, s.y(), 0}, {0, 0, h}, n, 1);
  addQuadGrid(m, {-hx, hy, 0}, {0, -s.y(), 0}, {0, 0, h}, n, 1);
  addQuadGrid(m, {hx, hy, 0}, {-s.x(), 0, 0}, {0, 0, h}, n, 1);
  addQuadGrid(m, {-hx, -hy, 0}, {s.x(), 0, 0}, {0, 0, h}, n, 1);
  addQuadGrid(m, {-hx, hy, 0}, {s.x(), 0, 0}, {0, -s.y(), 0}, n, n);
  // Inner walls (facing inward) and floor.
  addQuadGrid(m, {ix, iy, wall}, {0, -2 * iy, 0}, {0, 0, h - wall}, n, 1);
  addQuadGrid(m, {-ix, -iy, wall}, {0, 2 * iy, 0}, {0, 0, h - wall}, n, 1);
  addQuadGrid(m, {-ix, iy, wall}, {2 * ix, 0, 0}, {0, 0, h - wall}, n, 1);
  addQuadGrid(m, {ix, -iy, wall}, {-2 * ix, 0, 0}, {0, 0, h - wall}, n, 1);
  addQuadGrid(m, {-ix, -iy, wall}, {2 * ix, 0, 0}, {0, 2 * iy, 0}, n, n);
  // Rim.
  addQuadGrid(m, {-hx, -hy, h}, {s.x(), 0, 0}, {0, wall, 0}, n, 1);
  addQuadGrid(m, {hx, hy, h}, {-s.x(), 0, 0}, {0, -wall, 0}, n, 1);
  addQuadGrid(m, {-hx, hy - wall, h}, {0, -(s.y() - 2 * wall), 0}, {wall, 0, 0}, 1, n);
  addQuadGrid(m, {hx, -hy + wall, h}, {0, s.y() - 2 * wall, 0}, {-wall, 0, 0}, 1, n);
  return m;
}

}  // namespace rkg::drivers::sim
