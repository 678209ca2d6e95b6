// SPDX-License-Identifier: MIT
// /robot routes over the RobotSession's published state; JSON through nlohmann.
#include "server/robot_routes.h"

#include <charconv>
#include <string>

#include <nlohmann/json.hpp>

#include "executor/robot/robot_session.h"

namespace rkg::server {

namespace {

using executor::robot::RobotSession;
using nlohmann::json;

Reply jsonBody(int status, const json& j) {
  Reply r;
  r.status = status;
  r.contentType = "application/json";
  r.body = j.dump();
  return r;
}

/// The value of `key` in a raw query string ("" when absent; no percent-decoding needed for
/// the numbers and names these hooks take).
std::string queryValue(const std::string& query, std::string_view key) {
  std::size_t at = 0;
  while (at <= query.size()) {
    const std::size_t end = std::min(query.find('&', at), query.size());
    const std::string_view part(query.data() + at, end - at);
    if (part.size() > key.size() && part.substr(0, key.size()) == key && part[key.size()] == '=')
      return std::string(part.substr(key.size() + 1));
    at = end + 1;
  }
  return {};
}

json statusJson(const executor::robot::RobotStatus& s) {
  return json{{"driver", s.driver},
              {"state", s.state},
              {"estop", s.estop},
              {"fault", s.fault},
              {"faultReason", s.faultReason},
              {"time", s.time},
              {"scene", s.scene},
              {"jointPositions", s.jointPositions},
              {"jointVelocities", s.jointVelocities},
              {"toolPosition", s.toolPosition},
              {"toolOrientation", s.toolOrientation},
              {"gripper", s.gripper},
              {"running", s.running},
              {"watchdogTrips", s.watchdogTrips},
              {"watchdogAt", s.watchdogAt},
              {"restAt", s.restAt},
              {"stalledAt", s.stalledAt},
              {"estopAt", s.estopAt},
              {"stoppedAt", s.stoppedAt}};
}

json pointsJson(const std::vector<std::array<double, 2>>& points) {
  json a = json::array();
  for (const auto& p : points) a.push_back({p[0], p[1]});
  return a;
}

class SessionRoutes final : public RobotRoutes {
 public:
  SessionRoutes(RobotSession& session, const Endpoint& auth, bool testHooks)
      : session_(session), auth_(auth), testHooks_(testHooks) {}

  Reply state() override {
    return guarded([&] { return jsonBody(200, statusJson(session_.robotStatus())); });
  }

  Reply stop(const HttpRequest& request) override {
    return guarded([&] {
      auth_.authorizeWrite(request);
      session_.requestEmergencyStop();
      return jsonBody(200, statusJson(session_.robotStatus()));
    });
  }

  Reply reset(const HttpRequest& request) override {
    return guarded([&] {
      auth_.authorizeWrite(request);
      session_.releaseEmergencyStop();
      return jsonBody(200, statusJson(session_.robotStatus()));
    });
  }

  Reply camera() override {
    return guarded([&] {
      std::vector<unsigned char> jpeg = session_.cameraJpeg();
      if (jpeg.empty()) return errorReply(404, "no camera frame yet");
      Reply r;
      r.contentType = "image/jpeg";
      r.body.assign(jpeg.begin(), jpeg.end());
      r.headers.emplace_back("Cache-Control", "no-store");
      return r;
    });
  }

  Reply servo() override {
    return guarded([&] {
      const executor::robot::ServoView v = session_.servoView();
      json constraints = json::array();
      for (const auto& c : v.constraints)
        constraints.push_back({{"type", c.type},
                               {"description", c.description},
                               {"first", pointsJson(c.first)},
                               {"second", pointsJson(c.second)},
                               {"error", c.error}});
      return jsonBody(200, json{{"active", v.active},
                                {"phase", v.phase},
                                {"time", v.time},
                                {"axes", v.axes},
                                {"constraints", constraints},
                                {"errorNorm", v.errorNorm},
                                {"jacobian", v.jacobian},
                                {"jacobianRows", v.rows},
                                {"jacobianCols", v.cols},
                                {"singularValues", v.singularValues},
                                {"rank", v.rank},
                                {"prunedRows", v.prunedRows}});
    });
  }

  Reply testHook(const HttpRequest& request, std::string_view hook) override {
    return guarded([&] {
      if (!testHooks_) return errorReply(404, "robot test hooks are off (--robot-test-hooks)");
      auth_.authorizeWrite(request);
      if (hook == "stall") {
        const std::string s = queryValue(request.query, "seconds");
        double seconds = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), seconds);
        if (ec != std::errc() || end != s.data() + s.size() || !(seconds > 0) || seconds > 600)
          return errorReply(400, "stall: seconds=S with 0 < S <= 600");
        session_.stallControl(seconds);
        return jsonBody(200, json{{"stalled", seconds}});
      }
      if (hook == "fault") {
        const std::string kind = queryValue(request.query, "kind");
        drivers::Fault f = drivers::Fault::Communication;
        if (kind == "joint-limit")
          f = drivers::Fault::JointLimit;
        else if (!kind.empty() && kind != "communication")
          return errorReply(400, "fault: kind=communication|joint-limit");
        session_.injectFault(f, f == drivers::Fault::Communication ? "simulated disconnect"
                                                                   : "simulated joint-limit hit");
        return jsonBody(200, json{{"fault", drivers::faultName(f)}});
      }
      return errorReply(404, "unknown robot test hook");
    });
  }

 private:
  template <typename Fn>
  static Reply guarded(Fn&& fn) {
    try {
      return fn();
    } catch (...) {
      return errorReply(std::current_exception());
    }
  }

  RobotSession& session_;
  const Endpoint& auth_;
  bool testHooks_;
};

}  // namespace

std::unique_ptr<RobotRoutes> makeRobotRoutes(RobotSession& session, const Endpoint& auth,
                                             bool testHooks) {
  return std::make_unique<SessionRoutes>(session, auth, testHooks);
}

}  // namespace rkg::server
