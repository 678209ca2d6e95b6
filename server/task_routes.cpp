// SPDX-License-Identifier: MIT
// /tasks routes over the executor's TaskService; events stream as SSE.
#include "server/task_routes.h"

#include <chrono>
#include <memory>
#include <optional>
#include <string>

namespace rkg::server {

namespace {

template <typename Fn>
Reply guarded(Fn&& fn) {
  try {
    return fn();
  } catch (...) {  // a TaskError by its kind: server/error_mapping.cpp
    return errorReply(std::current_exception());
  }
}

bool finished(std::optional<executor::task::TaskState> state) {
  return state && executor::task::isFinal(*state);
}

}  // namespace

Reply TaskRoutes::submit(const HttpRequest& request) {
  return guarded([&] {
    auth_.authorizeWrite(request);
    std::string type = request.header("content-type");
    if (auto semi = type.find(';'); semi != std::string::npos) type.resize(semi);
    if (type.empty()) type = "application/json";
    executor::TaskSummary s = service_.submit(request.body, type);
    Reply r = jsonReply(201, s.toJson());
    r.headers.emplace_back("Location", executor::TaskService::location(s.id));
    return r;
  });
}

Reply TaskRoutes::list() {
  return guarded([&] {
    std::string body = "[";
    bool first = true;
    for (const auto& s : service_.list()) {
      if (!first) body += ',';
      first = false;
      body += s.toJson();
    }
    body += ']';
    return jsonReply(200, std::move(body));
  });
}

Reply TaskRoutes::get(std::string_view id) {
  return guarded([&] { return jsonReply(200, service_.get(id).toJson()); });
}

Reply TaskRoutes::cancel(const HttpRequest& request, std::string_view id) {
  return guarded([&] {
    auth_.authorizeWrite(request);
    return jsonReply(200, service_.cancel(id).toJson());
  });
}

Reply TaskRoutes::events(std::string_view id) {
  return guarded([&] {
    executor::TaskSummary now = service_.get(id);  // 404 for an unknown task
    auto queue = std::make_shared<executor::TaskEventQueue>();
    auto sub = std::make_shared<executor::Subscription>(service_.subscribe(id, queue));
    Reply r;
    r.contentType = "text/event-stream";
    r.headers.emplace_back("Cache-Control", "no-cache");
    std::string taskId(id);
    r.stream = [this, queue, sub, taskId, now](const Reply::Write& write) {
      if (!write("event: state\ndata: " + now.toJson() + "\n\n")) return;
      if (finished(now.state)) return;
      for (;;) {
        auto ev = queue->pop(std::chrono::milliseconds(1000));
        if (!ev) {
          // Keep-alive comment; also notices a task that ended before we subscribed.
          if (!write(": keep-alive\n\n")) return;
          if (finished(service_.get(taskId).state)) return;
          continue;
        }
        std::string kind = ev->kind == executor::TaskEvent::Kind::State ? "state" : "tick";
        if (!write("event: " + kind + "\ndata: " + ev->toJson() + "\n\n")) return;
        if (ev->kind == executor::TaskEvent::Kind::State && finished(ev->state)) return;
      }
    };
    return r;
  });
}

}  // namespace rkg::server
