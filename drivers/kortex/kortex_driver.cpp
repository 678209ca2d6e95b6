// SPDX-License-Identifier: MIT
// Kortex API implementation of RobotDriver (sessions, Base and BaseCyclic clients, actions).
#include "drivers/kortex/kortex_driver.h"

#include <BaseClientRpc.h>
#include <BaseCyclicClientRpc.h>
#include <RouterClient.h>
#include <SessionManager.h>
#include <TransportClientTcp.h>
#include <TransportClientUdp.h>

#include <chrono>
#include <cmath>
#include <future>
#include <numbers>
#include <thread>

#include "drivers/pose_eigen.h"

namespace rkg::drivers::kortex {

namespace k_api = Kinova::Api;

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;

/// Kortex poses are x, y, z in metres and Tait-Bryan angles theta_x, theta_y, theta_z in
/// degrees with R = Rz * Ry * Rx.
Pose poseFromKortex(double x, double y, double z, double tx, double ty, double tz) {
  return toPose(fromRpy({x, y, z}, tx / kDeg, ty / kDeg, tz / kDeg));
}

void poseToKortex(const Pose& p, k_api::Base::Pose* out) {
  const Eigen::Isometry3d t = toIsometry(p);
  const Eigen::Vector3d zyx = t.linear().eulerAngles(2, 1, 0);
  out->set_x(static_cast<float>(t.translation().x()));
  out->set_y(static_cast<float>(t.translation().y()));
  out->set_z(static_cast<float>(t.translation().z()));
  out->set_theta_x(static_cast<float>(zyx[2] * kDeg));
  out->set_theta_y(static_cast<float>(zyx[1] * kDeg));
  out->set_theta_z(static_cast<float>(zyx[0] * kDeg));
}

template <typename F>
auto guarded(const char* what, F&& f) {
  try {
    return f();
  } catch (const k_api::KDetailedException& e) {
    throw DriverError(Fault::Communication, std::string(what) + ": " + e.what());
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const DriverError*>(&e)) throw;
    throw DriverError(Fault::Communication, std::string(what) + ": " + e.what());
  }
}
}  // namespace

struct KortexDriver::Impl {
  KortexConfig config;
  k_api::TransportClientTcp tcp;
  k_api::TransportClientUdp udp;
  std::unique_ptr<k_api::RouterClient> router, cyclicRouter;
  std::unique_ptr<k_api::SessionManager> session, cyclicSession;
  std::unique_ptr<k_api::Base::BaseClient> base;
  std::unique_ptr<k_api::BaseCyclic::BaseCyclicClient> cyclic;
  Fault latched = Fault::None;
  int joints = 7;

  void requireNoFault(const char* what) const {
    if (latched != Fault::None)
      throw DriverError(latched,
                        std::string(what) + ": arm is faulted (" + faultName(latched) + ")");
  }

  /// Runs an action and waits for its end or abort notification.
  void execute(const k_api::Base::Action& action, double timeout) {
    std::promise<k_api::Base::ActionEvent> done;
    auto future = done.get_future();
    bool set = false;
    const auto handle = base->OnNotificationActionTopic(
        [&](k_api::Base::ActionNotification n) {
          const auto ev = n.action_event();
          if (!set && (ev == k_api::Base::ACTION_END || ev == k_api::Base::ACTION_ABORT)) {
            set = true;
            done.set_value(ev);
          }
        },
        k_api::Common::NotificationOptions());
    base->ExecuteAction(action);
    const auto status = future.wait_for(std::chrono::duration<double>(timeout));
    base->Unsubscribe(handle);
    if (status != std::future_status::ready) {
      base->Stop();
      throw DriverError(Fault::Timeout, "action did not finish in time");
    }
    if (future.get() == k_api::Base::ACTION_ABORT)
      throw DriverError(Fault::Unreachable, "the arm aborted the action");
  }
};

KortexDriver::KortexDriver(const KortexConfig& config) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.config = config;
  guarded("connect", [&] {
    auto onError = [](k_api::KError) {};
    m.tcp.connect(config.address, static_cast<uint32_t>(config.commandPort));
    m.router = std::make_unique<k_api::RouterClient>(&m.tcp, onError);
    m.udp.connect(config.address, static_cast<uint32_t>(config.cyclicPort));
    m.cyclicRouter = std::make_unique<k_api::RouterClient>(&m.udp, onError);
    k_api::Session::CreateSessionInfo info;
    info.set_username(config.username);
    info.set_password(config.password);
    info.set_session_inactivity_timeout(static_cast<uint32_t>(config.sessionTimeoutMs));
    info.set_connection_inactivity_timeout(static_cast<uint32_t>(config.connectionTimeoutMs));
    m.session = std::make_unique<k_api::SessionManager>(m.router.get());
    m.session->CreateSession(info);
    m.cyclicSession = std::make_unique<k_api::SessionManager>(m.cyclicRouter.get());
    m.cyclicSession->CreateSession(info);
    m.base = std::make_unique<k_api::Base::BaseClient>(m.router.get());
    m.cyclic = std::make_unique<k_api::BaseCyclic::BaseCyclicClient>(m.cyclicRouter.get());
    auto servoing = k_api::Base::ServoingModeInformation();
    servoing.set_servoing_mode(k_api::Base::ServoingMode::SINGLE_LEVEL_SERVOING);
    m.base->SetServoingMode(servoing);
    m.joints = static_cast<int>(m.base->GetActuatorCount().count());
    return 0;
  });
}

KortexDriver::~KortexDriver() {
  try {
    impl_->base->Stop();
    impl_->session->CloseSession();
    impl_->cyclicSession->CloseSession();
    impl_->router->SetActivationStatus(false);
    impl_->cyclicRouter->SetActivationStatus(false);
    impl_->tcp.disconnect();
    impl_->udp.disconnect();
  } catch (...) {
    // Closing a dead connection: nothing left to do.
  }
}

int KortexDriver::dof() const { return impl_->joints; }

JointState KortexDriver::jointState() {
  return guarded("jointState", [&] {
    const auto fb = impl_->cyclic->RefreshFeedback();
    JointState s;
    for (int i = 0; i < fb.actuators_size(); ++i) {
      s.position.push_back(fb.actuators(i).position() / kDeg);
      s.velocity.push_back(fb.actuators(i).velocity() / kDeg);
    }
    s.timestamp =
        std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    return s;
  });
}

Pose KortexDriver::toolPose() {
  return guarded("toolPose", [&] {
    const auto b = impl_->cyclic->RefreshFeedback().base();
    return poseFromKortex(b.tool_pose_x(), b.tool_pose_y(), b.tool_pose_z(), b.tool_pose_theta_x(),
                          b.tool_pose_theta_y(), b.tool_pose_theta_z());
  });
}

void KortexDriver::sendJointVelocities(std::span<const double> v) {
  impl_->requireNoFault("sendJointVelocities");
  if (static_cast<int>(v.size()) != dof())
    throw DriverError(Fault::InvalidCommand, "sendJointVelocities: wrong number of speeds");
  guarded("sendJointVelocities", [&] {
    k_api::Base::JointSpeeds speeds;
    for (int i = 0; i < dof(); ++i) {
      auto* s = speeds.add_joint_speeds();
      s->set_joint_identifier(static_cast<uint32_t>(i));
      s->set_value(static_cast<float>(v[i] * kDeg));
      s->set_duration(0);
    }
    impl_->base->SendJointSpeedsCommand(speeds);
    return 0;
  });
}

void KortexDriver::sendTwist(const Twist& t, ReferenceFrame frame) {
  impl_->requireNoFault("sendTwist");
  guarded("sendTwist", [&] {
    k_api::Base::TwistCommand cmd;
    cmd.set_reference_frame(frame == ReferenceFrame::Tool
                                ? k_api::Common::CARTESIAN_REFERENCE_FRAME_TOOL
                                : k_api::Common::CARTESIAN_REFERENCE_FRAME_BASE);
    cmd.set_duration(0);
    auto* tw = cmd.mutable_twist();
    tw->set_linear_x(static_cast<float>(t.linear[0]));
    tw->set_linear_y(static_cast<float>(t.linear[1]));
    tw->set_linear_z(static_cast<float>(t.linear[2]));
    tw->set_angular_x(static_cast<float>(t.angular[0] * kDeg));
    tw->set_angular_y(static_cast<float>(t.angular[1] * kDeg));
    tw->set_angular_z(static_cast<float>(t.angular[2] * kDeg));
    impl_->base->SendTwistCommand(cmd);
    return 0;
  });
}

void KortexDriver::moveToPose(const Pose& target, const MoveOptions& o) {
  impl_->requireNoFault("moveToPose");
  guarded("moveToPose", [&] {
    k_api::Base::Action action;
    action.set_name("rkg reach pose");
    action.set_application_data("");
    auto* reach = action.mutable_reach_pose();
    poseToKortex(target, reach->mutable_target_pose());
    if (o.maxLinearSpeed > 0 || o.maxAngularSpeed > 0) {
      auto* speed = reach->mutable_constraint()->mutable_speed();
      speed->set_translation(static_cast<float>(o.maxLinearSpeed > 0 ? o.maxLinearSpeed : 0.5));
      speed->set_orientation(
          static_cast<float>(o.maxAngularSpeed > 0 ? o.maxAngularSpeed * kDeg : 100));
    }
    impl_->execute(action, o.timeout > 0 ? o.timeout : impl_->config.actionTimeout);
    return 0;
  });
}

void KortexDriver::moveRelative(const Pose& delta, ReferenceFrame frame, const MoveOptions& o) {
  moveToPose(toPose(relativeTarget(toIsometry(toolPose()), toIsometry(delta), frame)), o);
}

void KortexDriver::moveToJoints(std::span<const double> target, const MoveOptions& o) {
  impl_->requireNoFault("moveToJoints");
  if (static_cast<int>(target.size()) != dof())
    throw DriverError(Fault::InvalidCommand, "moveToJoints: wrong number of angles");
  guarded("moveToJoints", [&] {
    k_api::Base::Action action;
    action.set_name("rkg reach joints");
    action.set_application_data("");
    auto* angles = action.mutable_reach_joint_angles()->mutable_joint_angles();
    for (int i = 0; i < dof(); ++i) {
      auto* a = angles->add_joint_angles();
      a->set_joint_identifier(static_cast<uint32_t>(i));
      double deg = std::fmod(target[i] * kDeg, 360.0);
      if (deg < 0) deg += 360.0;  // Kortex takes [0, 360)
      a->set_value(static_cast<float>(deg));
    }
    impl_->execute(action, o.timeout > 0 ? o.timeout : impl_->config.actionTimeout);
    return 0;
  });
}

void KortexDriver::setGripper(double position) {
  impl_->requireNoFault("setGripper");
  guarded("setGripper", [&] {
    k_api::Base::GripperCommand cmd;
    cmd.set_mode(k_api::Base::GRIPPER_POSITION);
    auto* finger = cmd.mutable_gripper()->add_finger();
    finger->set_finger_identifier(1);
    finger->set_value(static_cast<float>(std::clamp(position, 0.0, 1.0)));
    impl_->base->SendGripperCommand(cmd);
    // Wait until the fingers stop: at the target, or on an object.
    double last = -1;
    for (int i = 0; i < 60; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const double now = gripperPosition();
      if (std::abs(now - position) < 0.01 || std::abs(now - last) < 1e-3) break;
      last = now;
    }
    return 0;
  });
}

double KortexDriver::gripperPosition() {
  return guarded("gripperPosition", [&] {
    k_api::Base::GripperRequest req;
    req.set_mode(k_api::Base::GRIPPER_POSITION);
    const auto g = impl_->base->GetMeasuredGripperMovement(req);
    return g.finger_size() > 0 ? static_cast<double>(g.finger(0).value()) : 0.0;
  });
}

void KortexDriver::stop() {
  guarded("stop", [&] {
    impl_->base->Stop();
    return 0;
  });
}

void KortexDriver::emergencyStop() {
  impl_->latched = Fault::EmergencyStop;
  guarded("emergencyStop", [&] {
    impl_->base->ApplyEmergencyStop();
    return 0;
  });
}

Fault KortexDriver::fault() const { return impl_->latched; }

void KortexDriver::clearFaults() {
  guarded("clearFaults", [&] {
    impl_->base->ClearFaults();
    return 0;
  });
  impl_->latched = Fault::None;
}

}  // namespace rkg::drivers::kortex
