// SPDX-License-Identifier: MIT
// Scene files (JSON), container bookkeeping and dropping released objects.
#include "drivers/sim/scene.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "drivers/pose_eigen.h"

namespace rkg::drivers::sim {

namespace {
using nlohmann::json;
constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Vector3d vec3(const json& j, const char* what) {
  if (!j.is_array() || j.size() != 3) throw SceneError(std::string(what) + ": expected [x, y, z]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

void rgbToBgr(const json& j, std::uint8_t out[3]) {
  if (!j.is_array() || j.size() != 3) throw SceneError("color: expected [r, g, b]");
  for (int i = 0; i < 3; ++i) out[2 - i] = static_cast<std::uint8_t>(j[i].get<int>());
}

Eigen::Isometry3d poseFrom(const json& j, const char* posKey) {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  if (j.contains(posKey)) {
    const json& p = j[posKey];
    if (p.size() == 2)
      xyz = {p[0].get<double>(), p[1].get<double>(), 0};
    else
      xyz = vec3(p, posKey);
  }
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (j.contains("rpy_deg")) rpy = vec3(j["rpy_deg"], "rpy_deg") * kDeg;
  if (j.contains("yaw_deg")) rpy.z() = j["yaw_deg"].get<double>() * kDeg;
  return fromRpy(xyz, rpy.x(), rpy.y(), rpy.z());
}

/// Rotation taking local z to the named axis.
Eigen::Isometry3d axisFrame(const std::string& axis) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  if (axis == "x")
    t.linear() =
        Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  else if (axis == "y")
    t.linear() =
        Eigen::AngleAxisd(-std::numbers::pi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  else if (axis != "z")
    throw SceneError("axis must be x, y or z, not " + axis);
  return t;
}

struct PartResult {
  Mesh mesh;
  std::optional<Interior> interior;
};

PartResult makePart(const json& p, unsigned seed) {
  const std::string shape = p.value("shape", "");
  PartResult r;
  if (shape == "box") {
    r.mesh = makeBox(vec3(p.at("size"), "size"), p.value("subdivisions", 2));
  } else if (shape == "sphere") {
    const double rad = p.at("radius").get<double>();
    r.mesh = makeEllipsoid({rad, rad, rad});
  } else if (shape == "ellipsoid") {
    r.mesh = makeEllipsoid(vec3(p.at("radii"), "radii"));
  } else if (shape == "cylinder") {
    const double len = p.at("length").get<double>();
    r.mesh = makeCylinder(p.at("radius").get<double>(), len, p.value("segments", 20),
                          std::max(1, int(len / 0.03)));
    Mesh m;
    m.append(r.mesh, axisFrame(p.value("axis", "z")));
    r.mesh = std::move(m);
  } else if (shape == "open_cylinder") {
    const double top = p.at("radius").get<double>();
    const double wall = p.value("wall", 0.005);
    const double h = p.at("height").get<double>();
    r.mesh = makeOpenCylinder(top, p.value("bottom_radius", top), h, wall, p.value("segments", 28));
    Interior in;
    in.round = true;
    in.radius = top - wall;
    in.floor = wall;
    in.height = h;
    r.interior = in;
  } else if (shape == "open_box") {
    const Eigen::Vector3d size = vec3(p.at("size"), "size");
    const double wall = p.value("wall", 0.005);
    r.mesh = makeOpenBox(size, wall, p.value("subdivisions", 3));
    Interior in;
    in.round = false;
    in.halfSize = {size.x() / 2 - wall, size.y() / 2 - wall};
    in.floor = wall;
    in.height = size.z();
    r.interior = in;
  } else {
    throw SceneError("unknown shape '" + shape + "'");
  }
  std::uint8_t bgr[3] = {128, 128, 128};
  if (p.contains("color")) rgbToBgr(p["color"], bgr);
  r.mesh.paint(bgr, p.value("texture", 0.06), seed, p.value("checker", 0.0));
  return r;
}

SceneObject parseObject(const json& j, unsigned seed) {
  SceneObject o;
  o.name = j.at("name").get<std::string>();
  o.kind = j.value("kind", o.name);
  o.graspable = j.value("graspable", false);
  o.fixed = j.value("fixed", false);
  o.pose = poseFrom(j, "position");
  if (!j.contains("parts") || !j["parts"].is_array() || j["parts"].empty())
    throw SceneError("object " + o.name + ": needs a non-empty parts array");
  bool anyGraspPart = false;
  unsigned partSeed = seed;
  if (j["parts"][0].contains("color")) rgbToBgr(j["parts"][0]["color"], o.mainColor);
  for (const json& p : j["parts"]) {
    PartResult part = makePart(p, partSeed++);
    const Eigen::Isometry3d local = poseFrom(p, "offset");
    o.mesh.append(part.mesh, local);
    if (p.value("grasp", false)) {
      o.graspMesh.append(part.mesh, local);
      anyGraspPart = true;
    }
    if (part.interior && !o.interior) {
      Interior in = *part.interior;
      in.floor += local.translation().z();
      in.height += local.translation().z();
      o.interior = in;
    }
  }
  if (!anyGraspPart) o.graspMesh = o.mesh;
  if (j.contains("joint")) {
    const json& jj = j["joint"];
    PrismaticJoint pj;
    pj.axis = vec3(jj.at("axis"), "joint.axis").normalized();
    pj.limit = jj.value("limit", 0.2);
    pj.position = 0;
    pj.closedPose = o.pose;
    o.joint = pj;
  }
  if (j.contains("jitter")) {
    o.jitterPosition = j["jitter"].value("position", 0.0);
    o.jitterYaw = j["jitter"].value("yaw_deg", 0.0) * kDeg;
  }
  return o;
}
}  // namespace

std::pair<Eigen::Vector3d, Eigen::Vector3d> SceneObject::bounds() const {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d w = pose * v;
    lo = lo.cwiseMin(w);
    hi = hi.cwiseMax(w);
  }
  return {lo, hi};
}

Scene Scene::fromJson(const std::string& text) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw SceneError(std::string("scene is not valid JSON: ") + e.what());
  }
  Scene s;
  try {
    s.name = doc.value("name", "scene");
    if (doc.contains("table")) {
      const json& t = doc["table"];
      if (t.contains("center"))
        s.tableCenter = {t["center"][0].get<double>(), t["center"][1].get<double>()};
      if (t.contains("size"))
        s.tableSize = {t["size"][0].get<double>(), t["size"][1].get<double>()};
      if (t.contains("color")) rgbToBgr(t["color"], s.tableColor);
    }
    if (doc.contains("robot")) {
      const json& r = doc["robot"];
      if (r.contains("joints_deg")) {
        const json& q = r["joints_deg"];
        if (!q.is_array() || q.size() != 7) throw SceneError("robot.joints_deg: expected 7 angles");
        Eigen::Matrix<double, 7, 1> v;
        for (int i = 0; i < 7; ++i) v[i] = q[i].get<double>() * kDeg;
        s.start.joints = v;
      }
      if (r.contains("tool_pose")) s.start.toolPose = poseFrom(r["tool_pose"], "position");
    }
    unsigned seed = 1;
    for (const json& o : doc.value("objects", json::array())) {
      s.objects.push_back(parseObject(o, seed));
      seed += 101;
    }
    for (size_t i = 0; i < s.objects.size(); ++i)
      for (size_t k = 0; k < i; ++k)
        if (s.objects[i].name == s.objects[k].name)
          throw SceneError("duplicate object name " + s.objects[i].name);
    // Objects given with only x, y rest on what is under them; "in" names their container.
    const json objs = doc.value("objects", json::array());
    for (size_t i = 0; i < s.objects.size(); ++i) {
      const json& o = objs[i];
      if (o.contains("position") && o["position"].size() == 2) s.settle(s.objects[i]);
      if (o.contains("in")) {
        SceneObject& c = s.at(o["in"].get<std::string>());
        if (!c.interior) throw SceneError(c.name + " is not a container");
        s.objects[i].restingIn = c.name;
        s.objects[i].poseInContainer = c.pose.inverse() * s.objects[i].pose;
      }
    }
  } catch (const json::exception& e) {
    throw SceneError(std::string("scene field error: ") + e.what());
  }
  return s;
}

Scene Scene::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SceneError("cannot open scene file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return fromJson(ss.str());
  } catch (const SceneError& e) {
    throw SceneError(path + ": " + e.what());
  }
}

SceneObject* Scene::find(const std::string& n) {
  for (auto& o : objects)
    if (o.name == n) return &o;
  return nullptr;
}

const SceneObject* Scene::find(const std::string& n) const {
  for (const auto& o : objects)
    if (o.name == n) return &o;
  return nullptr;
}

SceneObject& Scene::at(const std::string& n) {
  if (SceneObject* o = find(n)) return *o;
  throw SceneError("no object named " + n);
}

namespace {
bool insideInterior(const SceneObject& c, const Eigen::Vector3d& world, double slack) {
  const Eigen::Vector3d p = c.pose.inverse() * world;
  const Interior& in = *c.interior;
  if (p.z() < in.floor - 0.01 || p.z() > in.height + slack) return false;
  if (in.round) return std::hypot(p.x(), p.y()) < in.radius;
  return std::abs(p.x()) < in.halfSize.x() && std::abs(p.y()) < in.halfSize.y();
}

Eigen::Vector3d centre(const SceneObject& o) {
  auto [lo, hi] = o.bounds();
  return (lo + hi) / 2;
}
}  // namespace

bool Scene::isInside(const std::string& object, const std::string& container) const {
  const SceneObject* o = find(object);
  const SceneObject* c = find(container);
  if (!o || !c || !c->interior || o == c) return false;
  return insideInterior(*c, centre(*o), 0.02);
}

std::string Scene::containerOf(const std::string& object) const {
  for (const auto& c : objects)
    if (c.interior && isInside(object, c.name)) return c.name;
  return {};
}

void Scene::settle(SceneObject& o) {
  auto [lo, hi] = o.bounds();
  const Eigen::Vector3d mid = (lo + hi) / 2;
  double support = 0;  // the table top
  const SceneObject* holder = nullptr;
  for (const auto& c : objects) {
    if (&c == &o || !c.interior) continue;
    // The container must be under the object's centre, with its rim below the object's bottom.
    Eigen::Vector3d probe = mid;
    probe.z() = (c.pose * Eigen::Vector3d(0, 0, c.interior->height)).z() - 1e-3;
    if (!insideInterior(c, probe, 0.0)) continue;
    if (lo.z() < probe.z() - 0.02) continue;  // already below the rim: not falling into it
    const double floorZ = (c.pose * Eigen::Vector3d(0, 0, c.interior->floor)).z();
    if (floorZ > support) {
      support = floorZ;
      holder = &c;
    }
  }
  o.pose.translation().z() += support - lo.z();
  o.restingIn = holder ? holder->name : std::string();
  if (holder) o.poseInContainer = holder->pose.inverse() * o.pose;
}

void Scene::setJointPosition(SceneObject& o, double position) {
  if (!o.joint) return;
  PrismaticJoint& j = *o.joint;
  j.position = std::clamp(position, 0.0, j.limit);
  o.pose = j.closedPose;
  o.pose.translation() += j.axis * j.position;
  carryContents(o);
}

void Scene::carryContents(const SceneObject& c) {
  for (auto& o : objects)
    if (o.restingIn == c.name) o.pose = c.pose * o.poseInContainer;
}

void Scene::randomize(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& o : objects) {
    if (o.jitterPosition <= 0 && o.jitterYaw <= 0) continue;
    const double dx = u(rng) * o.jitterPosition, dy = u(rng) * o.jitterPosition;
    const double yaw = u(rng) * o.jitterYaw;
    o.pose.translation() += Eigen::Vector3d(dx, dy, 0);
    o.pose.linear() =
        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * o.pose.linear();
    if (o.joint) o.joint->closedPose = o.pose;
    if (!o.restingIn.empty()) {
      if (const SceneObject* c = find(o.restingIn)) o.poseInContainer = c->pose.inverse() * o.pose;
    }
    carryContents(o);
  }
}

}  // namespace rkg::drivers::sim
