// SPDX-License-Identifier: MIT
// MJCF generation: the Gen3 from its DH table, the gripper, the table and the scene's objects.
#include "drivers/mujoco/model.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "drivers/pose_eigen.h"
#include "drivers/sim/gen3_kinematics.h"

namespace rkg::drivers::mujoco {

namespace {
using nlohmann::json;
using sim::SceneError;
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Collision bits: the table and objects collide with each other; arm links touch objects only;
// the gripper touches objects and the table.
constexpr const char* kStaticBits = R"( contype="1" conaffinity="1")";
constexpr const char* kObjectBits = R"( contype="1" conaffinity="3")";
constexpr const char* kArmBits = R"( contype="2" conaffinity="0")";
constexpr const char* kGripperBits = R"( contype="4" conaffinity="1")";
constexpr const char* kVisualBits = R"( contype="0" conaffinity="0")";

struct Rgba {
  double r = 0.5, g = 0.5, b = 0.5, a = 1;
};

std::string fmt(double v) {
  std::ostringstream s;
  s << std::setprecision(10) << (std::abs(v) < 1e-14 ? 0.0 : v);
  return s.str();
}

std::string vec(std::initializer_list<double> v) {
  std::string out;
  for (double x : v) out += (out.empty() ? "" : " ") + fmt(x);
  return out;
}

std::string posQuat(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.linear());
  const Eigen::Vector3d p = t.translation();
  return " pos=\"" + vec({p.x(), p.y(), p.z()}) + "\" quat=\"" + vec({q.w(), q.x(), q.y(), q.z()}) +
         "\"";
}

std::string rgbaAttr(const Rgba& c) { return " rgba=\"" + vec({c.r, c.g, c.b, c.a}) + "\""; }

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

Eigen::Isometry3d rotation(double angle, const Eigen::Vector3d& axis) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  return t;
}

Eigen::Vector3d vec3(const json& j, const char* what) {
  if (!j.is_array() || j.size() != 3) throw SceneError(std::string(what) + ": expected [x, y, z]");
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

/// A part's pose in its object's frame: `offset` and `rpy_deg`, as the scene files define it.
Eigen::Isometry3d partPose(const json& p) {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  if (p.contains("offset")) xyz = vec3(p["offset"], "offset");
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (p.contains("rpy_deg")) rpy = vec3(p["rpy_deg"], "rpy_deg") * kDeg;
  return fromRpy(xyz, rpy.x(), rpy.y(), rpy.z());
}

/// Rotation taking local z to the named axis (cylinders).
Eigen::Isometry3d axisFrame(const std::string& axis) {
  if (axis == "x") return rotation(kPi / 2, Eigen::Vector3d::UnitY());
  if (axis == "y") return rotation(-kPi / 2, Eigen::Vector3d::UnitX());
  if (axis != "z") throw SceneError("axis must be x, y or z, not " + axis);
  return Eigen::Isometry3d::Identity();
}

void rgbToHsv(double r, double g, double b, double& h, double& s, double& v) {
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
  v = mx;
  s = mx > 0 ? d / mx : 0;
  if (d <= 0) {
    h = 0;
  } else if (mx == r) {
    h = 60 * std::fmod((g - b) / d + 6, 6.0);
  } else if (mx == g) {
    h = 60 * ((b - r) / d + 2);
  } else {
    h = 60 * ((r - g) / d + 4);
  }
}

void hsvToRgb(double h, double s, double v, double& r, double& g, double& b) {
  h = std::fmod(h + 360, 360.0);
  const double c = v * s, x = c * (1 - std::abs(std::fmod(h / 60, 2.0) - 1)), m = v - c;
  const int sector = static_cast<int>(h / 60) % 6;
  const double rs[6] = {c, x, 0, 0, x, c}, gs[6] = {x, c, c, x, 0, 0}, bs[6] = {0, 0, x, c, c, x};
  r = rs[sector] + m;
  g = gs[sector] + m;
  b = bs[sector] + m;
}

/// One object's colour perturbation: a hue shift and saturation/value factors, drawn once per
/// object so all its parts change together and stay within their colour's name.
struct ColorShift {
  double hue = 0, saturation = 1, value = 1;

  Rgba apply(const json& rgb) const {
    if (!rgb.is_array() || rgb.size() != 3) throw SceneError("color: expected [r, g, b]");
    Rgba c{rgb[0].get<double>() / 255, rgb[1].get<double>() / 255, rgb[2].get<double>() / 255};
    double h, s, v;
    rgbToHsv(c.r, c.g, c.b, h, s, v);
    // Greys have no hue to keep; only their brightness changes.
    if (s > 0.15) {
      h += hue;
      s = std::clamp(s * saturation, 0.0, 1.0);
    }
    v = std::clamp(v * value, 0.0, 1.0);
    hsvToRgb(h, s, v, c.r, c.g, c.b);
    return c;
  }
};

class Writer {
 public:
  Writer(const ModelOptions& o, const GripperModel& g, const ArmModel& a)
      : options_(o), gripper_(g), arm_(a), rng_(o.seed) {}

  std::string document(const std::string& sceneJson, const sim::Scene& scene) {
    header(scene);
    out_ << "  <worldbody>\n";
    table(scene);
    robot();
    if (!sceneJson.empty()) objects(sceneJson, scene);
    out_ << "  </worldbody>\n";
    actuators();
    out_ << "</mujoco>\n";
    return out_.str();
  }

 private:
  void geom(const std::string& name, const std::string& type, std::initializer_list<double> size,
            const Eigen::Isometry3d& pose, const Rgba& c, const std::string& extra) {
    out_ << "      <geom";
    if (!name.empty()) out_ << " name=\"" << name << "\"";
    out_ << " type=\"" << type << "\" size=\"" << vec(size) << "\"" << posQuat(pose) << rgbaAttr(c)
         << extra << "/>\n";
  }

  void header(const sim::Scene& scene) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // The key light: from above, its direction and strength drawn from the seed.
    // Ambient, headlight and key light add up to at most ~1 on a surface facing up, so that a
    // lit colour does not clip in a channel (a clipped tan teabag turned yellow), and to 0.42
    // in the key light's shadow.
    double azimuth = 0.6, elevation = 62 * kDeg, intensity = 0.5;
    if (options_.seed != 0) {
      azimuth = u(rng_) * 2 * kPi;
      elevation = (45 + 35 * u(rng_)) * kDeg;
      intensity = 0.35 + 0.25 * u(rng_);
    }
    const Eigen::Vector3d dir(-std::cos(elevation) * std::cos(azimuth),
                              -std::cos(elevation) * std::sin(azimuth), -std::sin(elevation));
    const Eigen::Vector3d lightPos = Eigen::Vector3d(0.5, 0, 0) - 2.0 * dir;
    const double tr = scene.tableColor[2] / 255.0, tg = scene.tableColor[1] / 255.0,
                 tb = scene.tableColor[0] / 255.0;
    out_ << "<mujoco model=\"rkg_gen3_" << scene.name << "\">\n"
         << "  <compiler angle=\"radian\"/>\n"
         << "  <option timestep=\"" << fmt(options_.timestep)
         << "\" integrator=\"Euler\" cone=\"elliptic\" impratio=\"10\"/>\n"
         << "  <size nconmax=\"250\" njmax=\"800\"/>\n"
         << "  <statistic extent=\"2\" center=\"0.4 0 0.2\"/>\n"
         << "  <visual>\n"
         << "    <global offwidth=\"" << options_.renderWidth << "\" offheight=\""
         << options_.renderHeight << "\"/>\n"
         << "    <quality shadowsize=\"" << options_.shadowSize << "\" offsamples=\"0\"/>\n"
         << "    <map znear=\"0.005\" zfar=\"3\" shadowclip=\"0.6\"/>\n"
         << "    <headlight ambient=\"0.3 0.3 0.3\" diffuse=\"0.12 0.12 0.12\" "
            "specular=\"0 0 0\"/>\n"
         << "  </visual>\n"
         << "  <asset>\n"
         // A speckled surface (no grid lines that perception could take for edges).
         << "    <texture name=\"table_tex\" type=\"2d\" builtin=\"flat\" width=\"256\" "
            "height=\"256\" rgb1=\""
         << vec({tr, tg, tb}) << "\" mark=\"random\" random=\"0.12\" markrgb=\""
         << vec({tr * 0.9, tg * 0.9, tb * 0.9}) << "\"/>\n"
         << "    <material name=\"table_mat\" texture=\"table_tex\" texrepeat=\"6 6\" "
            "texuniform=\"false\" specular=\"0.1\"/>\n"
         << "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.55 0.6 0.65\" "
            "rgb2=\"0.25 0.27 0.3\" width=\"64\" height=\"64\"/>\n"
         << "  </asset>\n";
    lightLine_ = "    <light name=\"" + std::string(ModelNames::kKeyLight) +
                 "\" directional=\"true\" castshadow=\"" +
                 (options_.shadowSize > 0 ? "true" : "false") + "\"" + " pos=\"" +
                 vec({lightPos.x(), lightPos.y(), lightPos.z()}) + "\" dir=\"" +
                 vec({dir.x(), dir.y(), dir.z()}) + "\" diffuse=\"" +
                 vec({intensity, intensity, intensity}) + "\" specular=\"0.2 0.2 0.2\"/>\n";
  }

  void table(const sim::Scene& scene) {
    out_ << lightLine_;
    const Rgba white{1, 1, 1, 1};
    const double hx = scene.tableSize.x() / 2, hy = scene.tableSize.y() / 2;
    out_ << "      <geom name=\"" << ModelNames::kTable << "\" type=\"box\" size=\""
         << vec({hx, hy, 0.02}) << "\""
         << posQuat(translation(scene.tableCenter.x(), scene.tableCenter.y(), -0.02))
         << rgbaAttr(white) << " material=\"table_mat\" friction=\"0.6 0.005 0.0001\""
         << kStaticBits << "/>\n";
    const Rgba floor{scene.floorColor[2] / 255.0, scene.floorColor[1] / 255.0,
                     scene.floorColor[0] / 255.0, 1};
    geom("floor", "plane", {4, 4, 0.1}, translation(0.5, 0, -0.75), floor, kStaticBits);
  }

  void robot() {
    const auto& dh = sim::Gen3Kinematics::dhTable();
    const auto& limits = sim::Gen3Kinematics::limits();
    const Rgba metal{0.72, 0.73, 0.75, 1}, dark{0.18, 0.18, 0.2, 1};
    // The base: fixed to the table, visual only (the table carries it).
    geom("gen3_base", "cylinder", {0.055, 0.05}, translation(0, 0, 0.05), metal, kVisualBits);
    // Body j turns about its own z axis. Its frame is the DH frame before joint j's row:
    // the previous row's fixed part (Tz(d) Tx(a) Rx(alpha)), then the row's theta offset.
    auto fixedPart = [](const sim::DhRow& r) {
      return translation(0, 0, r.d) * translation(r.a, 0, 0) *
             rotation(r.alpha, Eigen::Vector3d::UnitX());
    };
    std::string indent = "    ";
    for (int j = 0; j < 7; ++j) {
      const sim::DhRow& prev = dh[j];
      const sim::DhRow& row = dh[j + 1];
      Eigen::Isometry3d rel = rotation(prev.thetaOffset, Eigen::Vector3d::UnitZ()) *
                              fixedPart(prev) * rotation(row.thetaOffset, Eigen::Vector3d::UnitZ());
      if (j > 0) rel = fixedPart(prev) * rotation(row.thetaOffset, Eigen::Vector3d::UnitZ());
      out_ << indent << "<body name=\"gen3_link" << j + 1 << "\"" << posQuat(rel) << ">\n";
      const sim::JointLimit& l = limits[j];
      out_ << indent << "  <joint name=\"" << ModelNames::arm(j)
           << "\" type=\"hinge\" axis=\"0 0 1\" armature=\"" << fmt(arm_.armature[j])
           << "\" damping=\"0.1\"";
      if (l.continuous)
        out_ << " limited=\"false\"";
      else
        out_ << " limited=\"true\" range=\"" << vec({l.lower, l.upper}) << "\"";
      out_ << "/>\n";
      const double radius = j < 4 ? 0.045 : 0.036;
      const std::string mass = " mass=\"" + fmt(arm_.linkMass[j]) + "\"" + kArmBits;
      // The link spans from this joint to the next joint's origin (0, 0, d) in this frame.
      if (std::abs(row.d) > 0.03) {
        out_ << indent << "  <geom name=\"gen3_link" << j + 1 << "_shell\" type=\"capsule\" size=\""
             << fmt(radius) << "\" fromto=\"0 0 0 0 0 " << fmt(row.d) << "\""
             << rgbaAttr(j % 2 ? metal : Rgba{0.62, 0.63, 0.66, 1}) << mass << "/>\n";
      } else {
        out_ << indent << "  <geom name=\"gen3_link" << j + 1 << "_shell\" type=\"sphere\" size=\""
             << fmt(radius * 1.05) << "\"" << rgbaAttr(metal) << mass << "/>\n";
      }
      indent += "  ";
    }
    // The flange (interface module): joint 7's row, then the gripper and the camera.
    out_ << indent << "<body name=\"" << ModelNames::kFlangeBody << "\""
         << posQuat(fixedPart(dh[7])) << ">\n";
    gripper(indent + "  ", dark);
    out_ << indent << "</body>\n";
    for (int j = 6; j >= 0; --j) {
      indent.resize(indent.size() - 2);
      out_ << indent << "</body>\n";
    }
  }

  void gripper(const std::string& in, const Rgba& dark) {
    const GripperModel& g = gripper_;
    const double tcp = sim::Gen3Kinematics::defaultTool().translation().z();
    const Eigen::Isometry3d tcpFrame = translation(0, 0, tcp);
    out_ << in << "<site name=\"" << ModelNames::kTcpSite << "\" size=\"0.003\""
         << posQuat(tcpFrame) << " rgba=\"1 0 0 0\"/>\n";
    // The camera: OpenCV convention in the mount (z forward, y down); MuJoCo cameras look along
    // -z with y up, a half turn about x.
    const Eigen::Isometry3d cam =
        tcpFrame * options_.cameraMount * rotation(kPi, Eigen::Vector3d::UnitX());
    out_ << in << "<camera name=\"" << ModelNames::kCamera << "\" fovy=\""
         << fmt(options_.cameraFovyDeg) << "\"" << posQuat(cam) << "/>\n";
    const double t = g.fingerThickness;
    const double palmMass = g.force > 0 ? arm_.gripperMass - 0.1 : arm_.gripperMass;
    out_ << in << "<geom name=\"gripper_coupling\" type=\"cylinder\" size=\"0.037 0.0175\""
         << posQuat(translation(0, 0, 0.0175)) << rgbaAttr(dark) << " mass=\"" << fmt(palmMass / 2)
         << "\"" << kGripperBits << "/>\n";
    const double palmZ = tcp + g.padHalfLength - g.fingerLength - 0.02;
    out_ << in << "<geom name=\"gripper_palm\" type=\"box\" size=\""
         << vec({(g.stroke + 2 * t + 0.01) / 2, 0.015, 0.02}) << "\""
         << posQuat(translation(0, 0, palmZ)) << rgbaAttr(Rgba{0.15, 0.14, 0.14, 1}) << " mass=\""
         << fmt(palmMass / 2) << "\"" << kGripperBits << "/>\n";
    // Each finger slides along the tool x axis from fully open (0) by up to half the stroke.
    const double zc = tcp + g.padHalfLength - g.fingerLength / 2;
    for (int side : {-1, 1}) {
      const bool left = side < 0;
      const char* name = left ? ModelNames::kLeftFinger : ModelNames::kRightFinger;
      const char* pad = left ? ModelNames::kLeftPad : ModelNames::kRightPad;
      out_ << in << "<body name=\"" << name << "\""
           << posQuat(translation(side * (g.stroke / 2 + t / 2), 0, zc)) << ">\n";
      out_ << in << "  <joint name=\"" << name << "\" type=\"slide\" axis=\"" << -side
           << " 0 0\" limited=\"true\" range=\"0 " << fmt(g.stroke / 2)
           << "\" armature=\"0.02\" damping=\"4\"/>\n";
      out_ << in << "  <geom name=\"" << pad << "\" type=\"box\" size=\""
           << vec({t / 2, g.padHalfWidth, g.fingerLength / 2}) << "\""
           << rgbaAttr(Rgba{0.19, 0.19, 0.2, 1}) << " mass=\"0.05\" friction=\"" << fmt(g.friction)
           << " 0.02 0.0001\" condim=\"4\" solmix=\"100\" solref=\"0.004 1\" solimp=\"0.95 0.99 "
              "0.001\""
           << kGripperBits << "/>\n";
      out_ << in << "</body>\n";
    }
  }

  void objects(const std::string& sceneJson, const sim::Scene& scene) {
    json doc;
    try {
      doc = json::parse(sceneJson);
    } catch (const json::exception& e) {
      throw SceneError(std::string("scene is not valid JSON: ") + e.what());
    }
    const json objs = doc.value("objects", json::array());
    if (objs.size() != scene.objects.size())
      throw SceneError("the scene text and the parsed scene have different objects");
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < objs.size(); ++i) {
      const sim::SceneObject& o = scene.objects[i];
      ColorShift shift;
      if (options_.seed != 0) {
        shift.hue = u(rng_) * options_.hueJitterDeg;
        shift.saturation = 1 + u(rng_) * options_.saturationJitter;
        shift.value = 1 + u(rng_) * options_.valueJitter;
      }
      try {
        object(objs[i], o, shift);
      } catch (const json::exception& e) {
        throw SceneError("object " + o.name + ": " + e.what());
      }
    }
  }

  void object(const json& j, const sim::SceneObject& o, const ColorShift& shift) {
    const auto [density, friction] = materialOf(o.kind);
    const std::string body = ModelNames::object(o.name);
    Eigen::Isometry3d pose = o.joint ? o.joint->closedPose : o.pose;
    if (!o.fixed && !o.joint) pose.translation().z() += 0.001;  // start just above its support
    out_ << "    <body name=\"" << body << "\"" << posQuat(pose) << ">\n";
    if (o.joint) {
      const Eigen::Vector3d axis = pose.linear().transpose() * o.joint->axis;
      out_ << "      <joint name=\"" << ModelNames::slide(o.name) << "\" type=\"slide\" axis=\""
           << vec({axis.x(), axis.y(), axis.z()}) << "\" limited=\"true\" range=\"0 "
           << fmt(o.joint->limit) << "\" damping=\"4\" frictionloss=\"0.3\" ref=\"0\"/>\n";
    } else if (!o.fixed) {
      out_ << "      <freejoint name=\"free_" << o.name << "\"/>\n";
    }
    const std::string bits = o.fixed ? kStaticBits : kObjectBits;
    const std::string material =
        " density=\"" + fmt(density) + "\" friction=\"" + fmt(friction) + " 0.005 0.0001\"" + bits;
    // Round parts get rolling friction, so that a fruit or a pen comes to rest.
    const std::string rolling = " density=\"" + fmt(density) + "\" friction=\"" + fmt(friction) +
                                " 0.01 0.002\" condim=\"6\"" + bits;
    int n = 0;
    for (const json& p : j.at("parts")) {
      const Eigen::Isometry3d local = partPose(p);
      const Rgba c = p.contains("color") ? shift.apply(p["color"]) : Rgba{};
      const std::string prefix = o.name + "_" + std::to_string(n++);
      const std::string shape = p.value("shape", "");
      const bool round = shape == "sphere" || shape == "ellipsoid" || shape == "cylinder";
      part(p, local, c, prefix, round ? rolling : material);
    }
    out_ << "    </body>\n";
  }

  void part(const json& p, const Eigen::Isometry3d& local, const Rgba& c, const std::string& name,
            const std::string& material) {
    const std::string shape = p.value("shape", "");
    if (shape == "box") {
      const Eigen::Vector3d s = vec3(p.at("size"), "size") / 2;
      geom(name, "box", {s.x(), s.y(), s.z()}, local, c, material);
    } else if (shape == "sphere") {
      geom(name, "sphere", {p.at("radius").get<double>()}, local, c, material);
    } else if (shape == "ellipsoid") {
      const Eigen::Vector3d r = vec3(p.at("radii"), "radii");
      geom(name, "ellipsoid", {r.x(), r.y(), r.z()}, local, c, material);
    } else if (shape == "cylinder") {
      geom(name, "cylinder", {p.at("radius").get<double>(), p.at("length").get<double>() / 2},
           local * axisFrame(p.value("axis", "z")), c, material);
    } else if (shape == "open_cylinder") {
      openCylinder(p, local, c, name, material);
    } else if (shape == "open_box") {
      const Eigen::Vector3d s = vec3(p.at("size"), "size");
      const double w = p.value("wall", 0.005);
      geom(name + "_floor", "box", {s.x() / 2, s.y() / 2, w / 2}, local * translation(0, 0, w / 2),
           c, material);
      for (int side : {-1, 1}) {
        geom(name + "_wx" + std::to_string(side + 1), "box", {w / 2, s.y() / 2, s.z() / 2},
             local * translation(side * (s.x() / 2 - w / 2), 0, s.z() / 2), c, material);
        geom(name + "_wy" + std::to_string(side + 1), "box", {s.x() / 2 - w, w / 2, s.z() / 2},
             local * translation(0, side * (s.y() / 2 - w / 2), s.z() / 2), c, material);
      }
    } else {
      throw SceneError("unknown shape '" + shape + "'");
    }
  }

  /// A vessel standing on z = 0: a round floor and a ring of (outward-leaning) wall slabs.
  void openCylinder(const json& p, const Eigen::Isometry3d& local, const Rgba& c,
                    const std::string& name, const std::string& material) {
    const double top = p.at("radius").get<double>();
    const double bottom = p.value("bottom_radius", top);
    const double h = p.at("height").get<double>();
    const double w = p.value("wall", 0.005);
    const int n = std::clamp(p.value("segments", 28) / 2, 12, 20);
    geom(name + "_floor", "cylinder", {bottom, w / 2}, local * translation(0, 0, w / 2), c,
         material);
    const double lean = std::atan2(top - bottom, h);
    const double mid = (top + bottom) / 2 - w / 2;
    const double halfWidth = kPi * (mid + w / 2) / n * 1.08;
    for (int k = 0; k < n; ++k) {
      const double phi = 2 * kPi * k / n;
      const Eigen::Isometry3d at = local * rotation(phi, Eigen::Vector3d::UnitZ()) *
                                   translation(mid, 0, h / 2) *
                                   rotation(lean, Eigen::Vector3d::UnitY());
      geom(name + "_w" + std::to_string(k), "box", {w / 2, halfWidth, h / 2 / std::cos(lean)}, at,
           c, material);
    }
  }

  void actuators() {
    out_ << "  <actuator>\n";
    for (int j = 0; j < 7; ++j)
      out_ << "    <motor name=\"gen3_motor" << j + 1 << "\" joint=\"" << ModelNames::arm(j)
           << "\" ctrllimited=\"true\" ctrlrange=\""
           << vec({-arm_.torqueLimit[j], arm_.torqueLimit[j]}) << "\"/>\n";
    // Each finger: a position servo (kp, kv) whose force is capped at the gripper's force.
    const double kp = 1500, kv = 12;
    for (const char* f : {ModelNames::kLeftFinger, ModelNames::kRightFinger})
      out_ << "    <general name=\"" << f << "\" joint=\"" << f
           << "\" gaintype=\"fixed\" biastype=\"affine\" gainprm=\"" << fmt(kp) << "\" biasprm=\""
           << vec({0, -kp, -kv}) << "\" ctrllimited=\"true\" ctrlrange=\"0 "
           << fmt(gripper_.stroke / 2) << "\" forcelimited=\"true\" forcerange=\""
           << vec({-gripper_.force, gripper_.force}) << "\"/>\n";
    out_ << "  </actuator>\n";
  }

  const ModelOptions& options_;
  const GripperModel& gripper_;
  const ArmModel& arm_;
  std::mt19937 rng_;
  std::ostringstream out_;
  std::string lightLine_;
};

}  // namespace

std::pair<double, double> materialOf(const std::string& kind) {
  struct Entry {
    const char* kind;
    double density, friction;
  };
  // Solid things by their bulk density; vessels by their walls' material.
  static const Entry table[] = {
      {"apple", 850, 0.9},  {"lemon", 900, 0.9},       {"fruit", 900, 0.9},
      {"candy", 1200, 0.8}, {"drink_can", 900, 0.6},   {"can", 900, 0.6},
      {"bottle", 800, 0.6}, {"marker_pen", 700, 0.7},  {"pen", 700, 0.7},
      {"teabag", 350, 0.9}, {"tennis_ball", 370, 1.0}, {"mug", 1800, 0.8},
      {"bowl", 1100, 0.7},  {"basket", 500, 0.9},      {"rectangular_box", 700, 0.8},
      {"drawer", 700, 0.5}, {"cabinet", 700, 0.5},
  };
  for (const Entry& e : table)
    if (kind == e.kind) return {e.density, e.friction};
  return {600, 0.8};
}

std::string buildMjcf(const std::string& sceneJson, const sim::Scene& scene,
                      const ModelOptions& options, const GripperModel& gripper,
                      const ArmModel& arm) {
  Writer w(options, gripper, arm);
  return w.document(sceneJson, scene);
}

std::string buildArmMjcf(const ModelOptions& options) {
  sim::Scene empty;
  empty.name = "arm";
  return buildMjcf("", empty, options);
}

}  // namespace rkg::drivers::mujoco
