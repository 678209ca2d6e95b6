// SPDX-License-Identifier: MIT
// The /robot routes: the arm's state, emergency stop and release, the latest camera frame and
// the servo controller's features, as request values in and replies out.
#pragma once

#include <memory>
#include <string_view>

#include "server/endpoint.h"
#include "server/protocol.h"

namespace rkg::executor::robot {
class RobotSession;
}

namespace rkg::server {

/// GET /robot, POST /robot/stop, POST /robot/reset, GET /robot/camera.jpg, GET /robot/servo,
/// and with test hooks on POST /robot/test/stall and /robot/test/fault. Writes (stop, reset,
/// hooks) need a token like every other write route. Thread-safe. An interface so that the
/// HTTP server mounts it without linking the robot (robot_routes.cpp joins rkgd with it).
class RobotRoutes {
 public:
  virtual ~RobotRoutes() = default;
  /// JSON: driver, state, estop, fault, jointPositions (rad), jointVelocities (rad/s), ...
  virtual Reply state() = 0;
  /// Emergency stop: the arm stops within one control period and the running task fails with
  /// the reason "emergency stop"; tasks fail at start until reset.
  virtual Reply stop(const HttpRequest& request) = 0;
  virtual Reply reset(const HttpRequest& request) = 0;
  /// image/jpeg: the newest camera frame (404 before the first).
  virtual Reply camera() = 0;
  /// JSON: the servo controller's latest step (features, constraint rows, Jacobian).
  virtual Reply servo() = 0;
  /// Test hooks (404 unless enabled): "stall" (?seconds=S: the control loop stops commanding
  /// while the world runs on), "fault" (?kind=communication|joint-limit: a driver fault).
  virtual Reply testHook(const HttpRequest& request, std::string_view hook) = 0;
};

/// Routes over `session`; `testHooks` enables testHook.
std::unique_ptr<RobotRoutes> makeRobotRoutes(executor::robot::RobotSession& session,
                                             const Endpoint& auth, bool testHooks);

}  // namespace rkg::server
