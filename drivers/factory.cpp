// SPDX-License-Identifier: MIT
// The driver factory: a name and options to a Workcell, with the safety layer always in place.
#include "drivers/factory.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "drivers/sim/sim_workcell.h"
#ifdef RKG_WITH_KORTEX
#include "drivers/kortex/kortex_driver.h"
#endif
#ifdef RKG_WITH_MUJOCO_DRIVER
#include "drivers/mujoco/mujoco_workcell.h"
#endif

namespace rkg::drivers {

namespace {

/// MuJoCo becomes the default driver once it runs the scenarios (issue 14 point 6); until
/// then it is chosen by name only.
constexpr bool kMujocoIsDefault = false;

#ifdef RKG_WITH_KORTEX
/// No eye-in-hand camera driver exists in this tree for the real arm (the Gen3 vision
/// module's streams are not read): frames are empty, so servo nodes fail with a lost feature
/// while blocking primitives still work.
class NoCamera final : public Camera {
 public:
  Intrinsics intrinsics() const override { return {}; }
  Frame grab() override { return {}; }
};

class KortexWorkcell final : public Workcell {
 public:
  KortexWorkcell(const WorkcellOptions& o) {
    kortex::KortexConfig config;
    if (!o.address.empty()) config.address = o.address;
    arm_ = std::make_unique<kortex::KortexDriver>(config);
    // A real arm's stop must not wait for the control thread: applied on the caller's thread.
    safety_ = std::make_unique<safety::SafetyDriver>(*arm_, clock_, o.safety, true);
  }
  const std::string& driverName() const override { return name_; }
  safety::SafetyDriver& robot() override { return *safety_; }
  Camera& camera() override { return camera_; }
  Clock& clock() override { return clock_; }
  bool simulated() const override { return false; }
  long steps() const override { return 0; }
  const SceneTruth* truth() const override { return nullptr; }

 private:
  std::string name_ = "kortex";
  SteadyClock clock_;
  NoCamera camera_;
  std::unique_ptr<kortex::KortexDriver> arm_;
  std::unique_ptr<safety::SafetyDriver> safety_;
};
#endif

}  // namespace

std::vector<DriverInfo> driverInfos() {
  std::vector<DriverInfo> out;
  out.push_back(
      {"kinematic", true, "the kinematic Gen3 simulator (drivers/sim: exact depth, rigid grasps)"});
#ifdef RKG_WITH_MUJOCO_DRIVER
  // Built; it runs where an offscreen EGL context can be made (its camera needs one).
  const std::string why = mujoco::unavailableReason();
  out.push_back({"mujoco", why.empty(),
                 why.empty() ? "the MuJoCo physics simulator (drivers/mujoco: contact grasps, "
                               "rendered camera; not yet the default)"
                             : "the MuJoCo physics simulator: " + why});
#else
  out.push_back({"mujoco", false,
                 "the MuJoCo physics simulator: not in this build (libmujoco-dev and EGL, "
                 "RKG_WITH_MUJOCO)"});
#endif
#ifdef RKG_WITH_KORTEX
  out.push_back({"kortex", true, "the real Gen3 through the Kortex API (--robot-address IP)"});
#else
  out.push_back({"kortex", false, "the real Gen3: configure with -DRKG_WITH_KORTEX=ON"});
#endif
  return out;
}

bool driverAvailable(const std::string& name) {
  for (const DriverInfo& d : driverInfos())
    if (d.name == name) return d.available;
  return false;
}

std::string defaultDriver() {
  return kMujocoIsDefault && driverAvailable("mujoco") ? "mujoco" : "kinematic";
}

std::string driverHelp() {
  std::string s;
  for (const DriverInfo& d : driverInfos()) {
    if (!s.empty()) s += "; ";
    s += d.name + (d.available ? "" : " (unavailable)");
  }
  return s + "; default " + defaultDriver();
}

std::unique_ptr<Workcell> openWorkcell(const WorkcellOptions& options) {
  const std::string name = options.driver.empty() ? defaultDriver() : options.driver;
  const DriverInfo* info = nullptr;
  const std::vector<DriverInfo> infos = driverInfos();
  for (const DriverInfo& d : infos)
    if (d.name == name) info = &d;
  if (info == nullptr)
    throw DriverError(Fault::InvalidCommand,
                      "unknown robot driver '" + name + "' (drivers: " + driverHelp() + ")");
  if (!info->available)
    throw DriverError(Fault::InvalidCommand,
                      "robot driver " + name + " is not available: " + info->note);
  if (name == "kinematic") {
    if (options.scene.empty())
      throw DriverError(Fault::InvalidCommand, "the kinematic simulator needs a scene file");
    return std::make_unique<sim::KinematicWorkcell>(options.scene, options.seed, options.safety);
  }
#ifdef RKG_WITH_MUJOCO_DRIVER
  if (name == "mujoco") {
    if (options.scene.empty())
      throw DriverError(Fault::InvalidCommand, "the MuJoCo simulator needs a scene file");
    return std::make_unique<mujoco::MujocoWorkcell>(options.scene, options.seed, options.safety);
  }
#endif
#ifdef RKG_WITH_KORTEX
  if (name == "kortex") return std::make_unique<KortexWorkcell>(options);
#endif
  throw DriverError(Fault::InvalidCommand, "robot driver " + name + " is not available");
}

std::vector<std::string> sceneObjectNames(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DriverError(Fault::InvalidCommand, "cannot open scene " + path);
  std::stringstream text;
  text << in.rdbuf();
  std::vector<std::string> names;
  try {
    const nlohmann::json doc = nlohmann::json::parse(text.str());
    for (const nlohmann::json& o : doc.value("objects", nlohmann::json::array()))
      names.push_back(o.at("name").get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw DriverError(Fault::InvalidCommand, "scene " + path + ": " + e.what());
  }
  return names;
}

}  // namespace rkg::drivers
