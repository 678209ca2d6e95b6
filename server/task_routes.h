// SPDX-License-Identifier: MIT
// The /tasks REST routes over the executor's TaskService: request values in, replies out.
#pragma once

#include <string_view>

#include "executor/task_service.h"
#include "server/endpoint.h"
#include "server/protocol.h"

namespace rkg::server {

/// POST /tasks, GET /tasks, GET /tasks/{id}, POST /tasks/{id}/cancel, GET /tasks/{id}/events.
/// Writes (submit, cancel) need a token like every other write route.
class TaskRoutes {
 public:
  TaskRoutes(executor::TaskService& service, const Endpoint& auth)
      : service_(service), auth_(auth) {}

  Reply submit(const HttpRequest& request);
  Reply list();
  Reply get(std::string_view id);
  Reply cancel(const HttpRequest& request, std::string_view id);
  /// Server-Sent Events: the task's state changes and ticks until it ends or the client goes.
  Reply events(std::string_view id);

 private:
  executor::TaskService& service_;
  const Endpoint& auth_;
};

}  // namespace rkg::server
