// SPDX-License-Identifier: MIT
// The cpp-httplib adapter: routes HTTP traffic to an Endpoint.
#pragma once

#include <memory>
#include <string>

#include "server/config.h"
#include "server/endpoint.h"

namespace httplib {
class Server;
}

namespace rkg::server {

class TaskRoutes;

/// Listens on config.bind:config.port and answers every request through `endpoint`. Sets
/// TCP_NODELAY on every connection and always installs an exception handler, so a throwing
/// handler answers 500 and never takes the process down.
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
  /// Adds the /tasks routes (call before listen()).
  void mountTasks(TaskRoutes& tasks);

 private:
  const ServerConfig& config_;
  Endpoint& endpoint_;
  std::unique_ptr<httplib::Server> http_;
  int port_ = 0;
};

}  // namespace rkg::server
