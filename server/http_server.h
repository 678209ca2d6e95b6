// SPDX-License-Identifier: MIT
// The cpp-httplib adapter: routes HTTP traffic to an Endpoint.
#pragma once

#include <memory>
#include <string>

#include "server/config.h"
#include "server/endpoint.h"
#include "server/metrics.h"

namespace httplib {
class Server;
}

namespace rkg::server {

class TaskRoutes;
class RobotRoutes;
class AdminRoutes;

/// Listens on config.bind:config.port and answers every request through `endpoint`. Accepted
/// connections wait in an epoll front end (server/detail/connection_hub.h) until a request
/// head has arrived whole; only then does a worker thread take them, so idle and slow
/// connections hold no thread. Always installs an exception handler, so a throwing handler
/// answers with the mapped status and never takes the process down.
class HttpServer {
 public:
  HttpServer(const ServerConfig& config, Endpoint& endpoint);
  ~HttpServer();
  /// Binds the socket; false when the address is taken. Port 0 picks a free port.
  bool bind();
  int port() const { return port_; }
  /// Serves until stop() (blocks).
  void listen();
  /// Stops accepting and returns from listen() once running requests are answered.
  void stop();
#if RKG_WITH_EXECUTOR
  /// Adds the /tasks routes (call before listen()).
  void mountTasks(TaskRoutes& tasks);
  /// Adds the /robot routes (robot_routes.h; call before listen()).
  void mountRobot(RobotRoutes& robot);
#endif
  /// Adds POST /admin/backup and POST /admin/prune (admin_routes.h; call before listen()).
  void mountAdmin(AdminRoutes& admin);
  /// Registers the connection figures (open, waiting, workers, closed by timeouts) in
  /// `metrics`; this server must outlive its use.
  void addMetrics(Metrics& metrics);
  /// Serves the requests in `bytes` as if a client had sent them on the connected socket
  /// `fd`, answering onto `fd`: the front end's head checks, then httplib's parsing and
  /// routing, without a listener (for fuzzing). False when `bytes` hold no request head.
  bool serveBytes(int fd, std::string bytes);

 private:
  const ServerConfig& config_;
  Endpoint& endpoint_;
  std::unique_ptr<httplib::Server> http_;
  int port_ = 0;
};

}  // namespace rkg::server
