// SPDX-License-Identifier: MIT
// The workcell behind the action nodes: world lifecycle, the servo group, primitives, the one
// loop that advances the world between ticks, and the state other threads read (GET /robot).
#include "executor/robot/robot_session.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "executor/control/scenario.h"
#include "executor/perception/object_description.h"
#include "executor/robot/robot_actions.h"

namespace rkg::executor::robot {

namespace fs = std::filesystem;
using control::StepStatus;
using control::stopQuietly;

namespace {

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

struct RobotSession::Impl {
  struct Entry {
    ActionId id = 0;
    bool servo = false;
    std::string node;
    std::vector<control::ConstraintSpec> constraints;
    ServoSettings settings;
    std::unique_ptr<control::Action> primitive;
    StepStatus status = StepStatus::Running;
    std::string reason;
    std::size_t record = 0;
  };

  SessionOptions options;
  std::string scenesDir;
  std::string scenePath;
  /// Replaced only under `worldMutex` (other threads reach its safety layer through it).
  std::unique_ptr<drivers::Workcell> world;
  mutable std::mutex worldMutex;
  std::atomic<bool> estop{false};
  // Test hooks, set from other threads and applied on the executor's.
  std::atomic<double> stallFor{0};
  double stallUntil = -1, stalledAt = -1;
  std::mutex faultMutex;
  std::optional<std::pair<drivers::Fault, std::string>> pendingFault;
  // What other threads read (publish).
  mutable std::mutex publishMutex;
  RobotStatus published;
  cv::Mat frame;  ///< the newest camera frame (a copy)
  long frameSequence = -1;
  double framePublishedAt = -1e9;
  ServoView servoView;
  std::unique_ptr<perception::Perception> perception;
  control::ControllerOptions controller;
  double target = 0;  ///< world time the current period runs to
  ActionId nextId = 1;
  std::map<ActionId, Entry> entries;
  std::vector<ActionRecord> records;
  double heldExtent = 0.02;
  long lastRecorded = -1;
  // Gripper features last perceived while the gripper held nothing.
  control::GripperMemory gripper;
  // The servo group: members (ids, in start order) and its controller.
  std::vector<ActionId> members;
  std::unique_ptr<control::ServoAction> servo;

  control::ActionContext context() {
    if (!world) throw std::runtime_error("no robot world is open");
    return {world->robot(), world->camera(), world->clock(), *perception};
  }

  std::string resolve(const std::string& scene) const {
    const fs::path p(scene);
    if (p.is_absolute() || fs::exists(p)) return p.string();
    if (fs::exists(fs::path(scenesDir) / p)) return (fs::path(scenesDir) / p).string();
    throw std::runtime_error("scene " + scene + " not found (scenes: " + scenesDir + ")");
  }

  /// Perception's model of `name`: the session's options, else what the knowledge base says
  /// about the object (perception::describeObject), never the simulator's definition of it.
  void addModel(const std::string& name) {
    if (name == perception::kGripper || perception->knows(name)) return;
    for (const perception::ObjectModel& m : options.objects)
      if (m.name == name) return perception->addObject(m);
    const auto described = perception::describeObject(name);
    if (!described)
      throw std::runtime_error("object " + name + ": no description (colour) to perceive it by");
    perception->addObject(perception::modelFor(*described));
  }

  void perceive() {
    const drivers::Frame f = world->camera().grab();
    perception->update(f);
  }

  bool holding() { return control::holdingSomething(world->robot()); }

  void finish(Entry& e, StepStatus s, std::string reason, std::vector<double> error = {}) {
    e.status = s;
    e.reason = std::move(reason);
    ActionRecord& r = records[e.record];
    r.status = s;
    r.reason = e.reason;
    r.seconds = world ? world->clock().now() - r.begin : 0;
    r.finalError = std::move(error);
  }

  std::vector<ActionId> runningServos() const {
    std::vector<ActionId> ids;
    for (const auto& [id, e] : entries)
      if (e.servo && e.status == StepStatus::Running) ids.push_back(id);
    return ids;
  }

  void stopGroup() {
    if (servo) servo->halt();
    servo.reset();
    members.clear();
  }

  /// (Re)starts the servo group when its membership changed.
  void regroup() {
    const std::vector<ActionId> now = runningServos();
    if (now == members && servo) return;
    stopGroup();
    if (now.empty()) return;
    std::vector<control::ConstraintSpec> stacked;
    control::ControllerOptions o = controller;
    std::vector<control::MotorAxis> axes;
    double timeout = 0;
    for (ActionId id : now) {
      const Entry& e = entries.at(id);
      stacked.insert(stacked.end(), e.constraints.begin(), e.constraints.end());
      for (control::MotorAxis a : e.settings.axes)
        if (std::find(axes.begin(), axes.end(), a) == axes.end()) axes.push_back(a);
      if (e.settings.timeout) timeout = std::max(timeout, *e.settings.timeout);
    }
    if (!axes.empty()) o.axes = axes;
    if (timeout > 0) o.timeout = timeout;
    servo = std::make_unique<control::ServoAction>(context(), std::move(stacked), o);
    members = now;
    servo->start();
  }

  /// The rows of each member in the stacked error.
  void finishGroup(StepStatus s, const std::string& reason) {
    const std::vector<double> error = servo->report().error;
    std::size_t row = 0;
    for (ActionId id : members) {
      Entry& e = entries.at(id);
      std::vector<double> mine;
      for (const control::ConstraintSpec& c : e.constraints) {
        const std::size_t n = static_cast<std::size_t>(control::constraintRows(c.type));
        for (std::size_t k = 0; k < n && row + k < error.size(); ++k)
          mine.push_back(error[row + k]);
        row += n;
      }
      finish(e, s, reason, std::move(mine));
    }
    servo.reset();
    members.clear();
    stopQuietly(world->robot());
  }

  /// Fails every running action with `reason` and stops the arm.
  void failRunning(const std::string& reason) {
    stopGroup();
    for (auto& [id, e] : entries) {
      if (e.status != StepStatus::Running) continue;
      if (e.primitive) e.primitive->halt();
      finish(e, StepStatus::Failure, reason);
    }
    if (world) stopQuietly(world->robot());
  }

  /// Applies what other threads asked for; throws when an emergency stop is latched.
  void applyRequests() {
    if (estop) {
      world->robot().requestEmergencyStop();  // idempotent; a new world gets it here too
      failRunning("emergency stop");
      publish(true);
      throw drivers::DriverError(drivers::Fault::EmergencyStop, "emergency stop");
    }
    {
      const std::lock_guard lock(faultMutex);
      if (pendingFault) {
        world->robot().injectFault(pendingFault->first, pendingFault->second);
        pendingFault.reset();
      }
    }
    if (const double s = stallFor.exchange(0); s > 0) {
      stalledAt = world->clock().now();
      stallUntil = stalledAt + s;
    }
  }

  /// Copies the state for other threads (with the camera frame and servo view when `full`).
  void publish(bool full) {
    if (!options.publish || !world) return;
    RobotStatus st;
    st.driver = world->driverName();
    st.scene = fs::path(scenePath).filename().string();
    st.time = world->clock().now();
    drivers::safety::SafetyDriver& robot = world->robot();
    const drivers::JointState js = robot.jointState();
    st.jointPositions = js.position;
    st.jointVelocities = js.velocity;
    const drivers::Pose p = robot.toolPose();
    st.toolPosition = p.position;
    st.toolOrientation = p.orientation;
    st.gripper = robot.gripperPosition();
    const drivers::safety::SafetyStatus ss = robot.status();
    st.estop = ss.estop || estop;
    st.fault = drivers::faultName(ss.fault);
    st.faultReason = ss.faultReason;
    st.watchdogTrips = ss.watchdogTrips;
    st.watchdogAt = ss.watchdogAt;
    st.restAt = ss.restAt;
    st.estopAt = ss.estopAt;
    st.stoppedAt = ss.stoppedAt;
    st.stalledAt = stalledAt;
    for (const auto& [id, e] : entries)
      if (e.status == StepStatus::Running) st.running.push_back(e.node);
    st.state = st.estop                           ? "estop"
               : ss.fault != drivers::Fault::None ? "fault"
               : !st.running.empty()              ? "moving"
                                                  : "idle";
    cv::Mat copy;
    long sequence = -1;
    ServoView view = makeServoView();
    // The camera is grabbed at most every 0.1 s for this: a grab renders a simulator's frame,
    // and the controller's own grabs should see the same frames as without publishing.
    full = full && st.time - framePublishedAt >= 0.1;
    if (full) {
      framePublishedAt = st.time;
      const drivers::Frame f = world->camera().grab();
      if (!f.color.empty() && f.sequence != frameSequence) {
        copy = f.color.clone();
        sequence = f.sequence;
      }
    }
    const std::lock_guard lock(publishMutex);
    published = std::move(st);
    if (!copy.empty()) {
      frame = std::move(copy);
      frameSequence = sequence;
    }
    servoView = std::move(view);
  }

  ServoView makeServoView() const {
    ServoView v;
    v.time = world ? world->clock().now() : 0;
    if (!servo) return v;
    v.active = true;
    const control::ServoSnapshot snap = servo->snapshot();
    v.phase = snap.phase;
    for (control::MotorAxis a : snap.axes) v.axes.emplace_back(control::motorAxisName(a));
    std::size_t row = 0;
    for (std::size_t i = 0; i < snap.constraints.size(); ++i) {
      const control::ConstraintSpec& c = snap.constraints[i];
      ServoView::Constraint out;
      out.type = control::constraintName(c.type);
      out.description = c.describe();
      if (i < snap.operands.size()) {
        for (const auto& p : snap.operands[i].first) out.first.push_back({p.u, p.v});
        for (const auto& p : snap.operands[i].second) out.second.push_back({p.u, p.v});
      }
      const std::size_t n = static_cast<std::size_t>(control::constraintRows(c.type));
      for (std::size_t k = 0; k < n && row + k < snap.error.size(); ++k)
        out.error.push_back(snap.error[row + k]);
      row += n;
      v.constraints.push_back(std::move(out));
    }
    v.errorNorm = snap.errorNorm;
    v.jacobian = snap.jacobian;
    v.rows = snap.rows;
    v.cols = snap.cols;
    v.singularValues = snap.singularValues;
    v.rank = snap.rank;
    v.prunedRows = snap.prunedRows;
    return v;
  }

  /// One control step of everything running; false when nothing runs.
  bool stepOnce() {
    bool busy = false;
    try {
      regroup();
      if (servo) {
        busy = true;
        const StepStatus s = servo->step();
        if (s != StepStatus::Running) finishGroup(s, servo->reason());
      }
    } catch (const std::exception& e) {
      if (servo || !members.empty()) {
        for (ActionId id : members) finish(entries.at(id), StepStatus::Failure, e.what());
        servo.reset();
        members.clear();
      }
      for (ActionId id : runningServos()) finish(entries.at(id), StepStatus::Failure, e.what());
      stopQuietly(world->robot());
    }
    for (auto& [id, e] : entries) {
      if (e.servo || e.status != StepStatus::Running) continue;
      busy = true;
      try {
        const StepStatus s = e.primitive->step();
        if (s != StepStatus::Running) finish(e, s, e.primitive->reason());
      } catch (const std::exception& ex) {
        stopQuietly(world->robot());
        finish(e, StepStatus::Failure, ex.what());
      }
    }
    return busy;
  }

  void record() {
    if (options.recordDir.empty() || !world) return;
    const drivers::Frame f = world->camera().grab();
    if (f.sequence == lastRecorded || f.color.empty()) return;
    lastRecorded = f.sequence;
    char name[32];
    std::snprintf(name, sizeof name, "%05ld.png", f.sequence);
    cv::imwrite((fs::path(options.recordDir) / name).string(), f.color);
  }

  void haltAll() { failRunning("halted"); }

  /// Replaces the world (under the lock other threads take to reach its safety layer).
  void setWorld(std::unique_ptr<drivers::Workcell> next) {
    std::unique_ptr<drivers::Workcell> old;
    {
      const std::lock_guard lock(worldMutex);
      old = std::move(world);
      world = std::move(next);
      if (world && estop) world->robot().requestEmergencyStop();
    }
    stallUntil = stalledAt = -1;
    framePublishedAt = -1e9;
  }
};

RobotSession::RobotSession(SessionOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->scenesDir = options.scenesDir.empty() ? control::defaultScenesDir() : options.scenesDir;
  impl_->controller = options.controller;
  impl_->options = std::move(options);
}

RobotSession::~RobotSession() = default;

void RobotSession::openScene(const std::string& scene, unsigned seed) {
  Impl& m = *impl_;
  m.haltAll();
  m.entries.clear();
  m.records.clear();
  m.members.clear();
  m.servo.reset();
  m.perception.reset();
  m.setWorld(nullptr);
  const std::string path = m.resolve(scene);
  drivers::WorkcellOptions wo;
  wo.driver = m.options.driver;
  wo.scene = path;
  wo.seed = seed;
  wo.address = m.options.robotAddress;
  wo.safety = m.options.safety;
  try {
    m.setWorld(drivers::openWorkcell(wo));
  } catch (const std::exception& e) {
    throw std::runtime_error("scene " + scene + ": " + e.what());
  }
  m.scenePath = path;
  m.perception = std::make_unique<perception::Perception>(std::vector<perception::ObjectModel>{});
  m.target = m.world->clock().now();
  m.lastRecorded = -1;
  m.gripper.clear();
  m.heldExtent = 0.02;
  if (!m.options.recordDir.empty()) fs::create_directories(m.options.recordDir);
  m.gripper.capture(m.world->camera(), *m.perception);
  m.publish(true);
}

bool RobotSession::isOpen() const { return impl_->world != nullptr; }
const std::string& RobotSession::scenePath() const { return impl_->scenePath; }

std::vector<std::string> RobotSession::objectNames(const bt::NodeSpec& tree) {
  std::vector<std::string> names;
  auto note = [&](const std::string& n) {
    if (!n.empty() && n != perception::kGripper &&
        std::find(names.begin(), names.end(), n) == names.end())
      names.push_back(n);
  };
  auto walk = [&](auto& self, const bt::NodeSpec& n) -> void {
    if (const std::string* p = n.params.find("points"))
      for (const std::string& w : words(*p))
        if (const auto dot = w.find('.'); dot != std::string::npos && dot > 0)
          note(w.substr(0, dot));
    if (const std::string* o = n.params.find("object")) note(*o);
    for (const bt::NodeSpec& c : n.children) self(self, c);
  };
  walk(walk, tree);
  return names;
}

bool RobotSession::usesRobot(const bt::NodeSpec& tree) {
  static const std::vector<std::string> kTypes = robotActionTypes();
  if (std::find(kTypes.begin(), kTypes.end(), tree.type) != kTypes.end()) return true;
  for (const bt::NodeSpec& c : tree.children)
    if (usesRobot(c)) return true;
  return false;
}

std::string RobotSession::chooseScene(const task::TaskDescription& task) const {
  const Impl& m = *impl_;
  if (!task.scene.empty()) return task.scene;
  const std::vector<std::string> names =
      task.tree ? objectNames(*task.tree) : std::vector<std::string>{};
  auto fits = [&](const std::string& path) {
    try {
      const std::vector<std::string> has = drivers::sceneObjectNames(path);
      for (const std::string& n : names)
        if (std::find(has.begin(), has.end(), n) == has.end()) return false;
      return true;
    } catch (const std::exception&) {
      return false;
    }
  };
  std::string fallback;
  try {
    fallback = m.resolve(m.options.defaultScene);
    if (fits(fallback)) return fallback;
  } catch (const std::exception&) {
    fallback.clear();
  }
  std::vector<fs::path> files;
  if (fs::is_directory(m.scenesDir))
    for (const auto& e : fs::directory_iterator(m.scenesDir))
      if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files)
    if (fits(f.string())) return f.string();
  if (!fallback.empty()) return fallback;
  throw std::runtime_error("no scene has every object of the task");
}

drivers::Workcell& RobotSession::workcell() {
  if (!impl_->world) throw std::runtime_error("no robot world is open");
  return *impl_->world;
}

double RobotSession::now() const { return impl_->world ? impl_->world->clock().now() : 0; }
long RobotSession::simSteps() const { return impl_->world ? impl_->world->steps() : 0; }
std::string RobotSession::heldObject() const {
  const drivers::SceneTruth* t = impl_->world ? impl_->world->truth() : nullptr;
  return t ? t->heldObject() : std::string();
}
bool RobotSession::isInside(const std::string& object, const std::string& container) const {
  const drivers::SceneTruth* t = impl_->world ? impl_->world->truth() : nullptr;
  return t && t->isInside(object, container) && t->heldObject() != object;
}
void RobotSession::setControllerDefaults(const control::ControllerOptions& options) {
  impl_->options.controller = options;
  impl_->controller = options;
}
const control::ControllerOptions& RobotSession::controllerDefaults() const {
  return impl_->options.controller;
}
void RobotSession::setObjectModels(std::vector<perception::ObjectModel> models) {
  impl_->options.objects = std::move(models);
}
void RobotSession::setRecordDir(std::string dir) { impl_->options.recordDir = std::move(dir); }
void RobotSession::setDriver(std::string driver) { impl_->options.driver = std::move(driver); }
const std::string& RobotSession::driver() const { return impl_->options.driver; }

void RobotSession::requestEmergencyStop() {
  Impl& m = *impl_;
  m.estop = true;
  const std::lock_guard lock(m.worldMutex);
  if (m.world) m.world->robot().requestEmergencyStop();
}

void RobotSession::releaseEmergencyStop() {
  Impl& m = *impl_;
  m.estop = false;
  const std::lock_guard lock(m.worldMutex);
  if (m.world) m.world->robot().requestRelease();
  const std::lock_guard publishLock(m.publishMutex);
  m.published.estop = false;
  if (m.published.state == "estop") m.published.state = "idle";
}

bool RobotSession::emergencyStopped() const { return impl_->estop; }

RobotStatus RobotSession::robotStatus() const {
  const Impl& m = *impl_;
  RobotStatus s;
  {
    const std::lock_guard lock(m.publishMutex);
    s = m.published;
  }
  if (s.driver.empty())
    s.driver = m.options.driver.empty() ? drivers::defaultDriver() : m.options.driver;
  if (m.estop) {
    s.estop = true;
    s.state = "estop";
  }
  return s;
}

std::vector<unsigned char> RobotSession::cameraJpeg(int quality) const {
  cv::Mat f;
  {
    const std::lock_guard lock(impl_->publishMutex);
    f = impl_->frame;  // shares the buffer: published frames are never written again
  }
  std::vector<unsigned char> out;
  if (!f.empty()) cv::imencode(".jpg", f, out, {cv::IMWRITE_JPEG_QUALITY, quality});
  return out;
}

ServoView RobotSession::servoView() const {
  const std::lock_guard lock(impl_->publishMutex);
  return impl_->servoView;
}

void RobotSession::stallControl(double seconds) { impl_->stallFor = seconds; }

void RobotSession::injectFault(drivers::Fault fault, std::string why) {
  const std::lock_guard lock(impl_->faultMutex);
  impl_->pendingFault.emplace(fault, std::move(why));
}

void RobotSession::beginTask(const task::TaskDescription& task) {
  Impl& m = *impl_;
  if (!task.tree || !usesRobot(*task.tree)) {
    // A tree without robot actions: no world to run (and none to advance).
    m.haltAll();
    m.entries.clear();
    m.records.clear();
    m.perception.reset();
    m.setWorld(nullptr);
    m.scenePath.clear();
    return;
  }
  if (m.estop) throw std::runtime_error("emergency stop: the arm is stopped until it is reset");
  openScene(chooseScene(task), task.sceneSeed);
  m.controller = m.options.controller;
  const std::string& mode = task.controlMode;
  if (mode.size() >= 15 && mode.ends_with("WaypointControl"))
    m.controller.mode = control::ControlMode::Waypoint;
  else if (mode.ends_with("VelocityControl"))
    m.controller.mode = control::ControlMode::Velocity;
  if (task.tree)
    for (const std::string& n : objectNames(*task.tree)) m.addModel(n);
}

void RobotSession::advance(std::chrono::nanoseconds period) {
  advanceSeconds(std::chrono::duration<double>(period).count());
}

void RobotSession::advanceSeconds(double seconds) {
  Impl& m = *impl_;
  if (!m.world) return;
  drivers::Clock& clock = m.world->clock();
  m.target += seconds;
  const double controlPeriod = m.controller.mode == control::ControlMode::Velocity
                                   ? 1.0 / std::max(1.0, m.controller.rate)
                                   : 0.01;
  while (clock.now() + 1e-9 < m.target) {
    m.applyRequests();
    // A stalled control loop (test hook) makes no step; the world and its safety layer run on.
    const bool stalled = clock.now() < m.stallUntil;
    const bool busy = stalled ? true : m.stepOnce();
    // A real arm's envelope is watched here; a simulator's also on every one of its steps.
    if (!m.world->simulated()) m.world->robot().watch();
    m.record();
    m.publish(!stalled);
    m.applyRequests();
    const double left = m.target - clock.now();
    if (left <= 1e-9) break;
    clock.sleepFor(busy ? std::min(controlPeriod, left) : left);
  }
  m.publish(true);
}

void RobotSession::endTask(const task::TaskDescription&, bool) { impl_->haltAll(); }

RobotSession::ActionId RobotSession::startServo(std::string node,
                                                std::vector<control::ConstraintSpec> constraints,
                                                ServoSettings settings) {
  Impl& m = *impl_;
  (void)m.context();
  const bool held = m.holding();
  if (!held) m.gripper.capture(m.world->camera(), *m.perception);
  for (const control::ConstraintSpec& c : constraints)
    for (const control::Operand* op : {&c.first, &c.second})
      if (op->feature && op->feature->object != perception::kGripper)
        m.addModel(op->feature->object);
  // While an object is held it hides the fingers: gripper operands become fixed pixels.
  if (held) m.gripper.fixHeld(constraints, m.world->camera(), *m.perception);
  std::string description;
  for (const control::ConstraintSpec& c : constraints)
    description += (description.empty() ? "" : " || ") + c.describe();
  Impl::Entry e;
  e.id = m.nextId++;
  e.servo = true;
  e.node = std::move(node);
  e.constraints = std::move(constraints);
  e.settings = std::move(settings);
  e.record = m.records.size();
  m.records.push_back({e.node, description, StepStatus::Running, {}, now(), 0, {}});
  const ActionId id = e.id;
  m.entries.emplace(id, std::move(e));
  return id;
}

RobotSession::ActionId RobotSession::startPrimitive(std::string node, std::string description,
                                                    const PrimitiveFactory& make) {
  Impl& m = *impl_;
  Impl::Entry e;
  e.id = m.nextId++;
  e.node = std::move(node);
  e.primitive = make(m.context());
  e.primitive->start();
  e.record = m.records.size();
  m.records.push_back({e.node, std::move(description), StepStatus::Running, {}, now(), 0, {}});
  const ActionId id = e.id;
  m.entries.emplace(id, std::move(e));
  return id;
}

RobotSession::ActionState RobotSession::state(ActionId id) const {
  const auto it = impl_->entries.find(id);
  if (it == impl_->entries.end()) return {StepStatus::Failure, "the robot world was reset"};
  return {it->second.status, it->second.reason};
}

void RobotSession::halt(ActionId id) {
  Impl& m = *impl_;
  const auto it = m.entries.find(id);
  if (it == m.entries.end()) return;
  Impl::Entry& e = it->second;
  if (e.status == StepStatus::Running) {
    if (e.servo) {
      // The group restarts without this node at the next control step; stop the arm now.
      m.stopGroup();
    } else {
      e.primitive->halt();
    }
    if (m.world) stopQuietly(m.world->robot());
    m.finish(e, StepStatus::Failure, "halted");
  }
  m.entries.erase(it);
}

const std::vector<ActionRecord>& RobotSession::records() const { return impl_->records; }

bool RobotSession::holding() {
  if (!impl_->world) return false;
  return impl_->holding();
}

std::optional<double> RobotSession::objectHeight(const std::string& object) {
  Impl& m = *impl_;
  if (!m.world) return std::nullopt;
  m.addModel(object);
  m.perceive();
  const auto top = m.perception->depth(object, 0.1);
  const auto around = m.perception->surroundDepth(object);
  if (!top || !around || *around <= *top) return std::nullopt;
  return *around - *top;
}

double RobotSession::heldExtent() const { return impl_->heldExtent; }
void RobotSession::setHeldExtent(double metres) { impl_->heldExtent = metres; }

}  // namespace rkg::executor::robot
