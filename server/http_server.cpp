// SPDX-License-Identifier: MIT
// Route registration and the translation between httplib's request/response and ours.
#include "server/http_server.h"

#include "server/task_routes.h"

#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <pthread.h>
#include <sys/socket.h>

#include <algorithm>
#include <cctype>

#include "server/log.h"

namespace rkg::server {
namespace {

HttpRequest toRequest(const httplib::Request& req) {
  HttpRequest r;
  r.method = req.method;
  r.path = req.path;
  if (auto q = req.target.find('?'); q != std::string::npos) r.query = req.target.substr(q + 1);
  for (const auto& [k, v] : req.headers) {
    std::string name = k;
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    r.headers.emplace_back(std::move(name), v);
  }
  r.body = req.body;
  return r;
}

void apply(Reply reply, httplib::Response& res) {
  res.status = reply.status;
  for (auto& [k, v] : reply.headers) res.set_header(k.c_str(), v);
  if (reply.stream) {
    auto stream = std::move(reply.stream);
    res.set_chunked_content_provider(reply.contentType, [stream](size_t, httplib::DataSink& sink) {
      try {
        stream([&](std::string_view c) { return sink.write(c.data(), c.size()); });
      } catch (const std::exception& e) {  // headers are gone: all we can do is cut the body
        log(LogLevel::Warn, std::string("response cut: ") + e.what());
        return false;
      }
      sink.done();
      return true;
    });
  } else if (!reply.contentType.empty()) {
    res.set_content(std::move(reply.body), reply.contentType.c_str());
  }
}

/// Debian's cpp-httplib 0.11 listens with a backlog of 5, so a burst of new connections is
/// refused or reset. Linux lets listen() be called again on a listening socket to change the
/// backlog: find ours (listening, bound to `port`) among our descriptors and raise it.
void raiseListenBacklog(int port) {
  for (int fd = 3; fd < 4096; ++fd) {
    int listening = 0;
    socklen_t len = sizeof listening;
    if (getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &listening, &len) != 0 || !listening) continue;
    sockaddr_storage addr{};
    socklen_t alen = sizeof addr;
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &alen) != 0) continue;
    int p = addr.ss_family == AF_INET    ? ntohs(reinterpret_cast<sockaddr_in*>(&addr)->sin_port)
            : addr.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port)
                                         : -1;
    if (p == port) ::listen(fd, SOMAXCONN);
  }
}

/// httplib's pool with its threads named (per-thread CPU figures then say which are HTTP's).
class NamedThreadPool final : public httplib::TaskQueue {
 public:
  explicit NamedThreadPool(size_t n) : pool_(n) {}
  void enqueue(std::function<void()> fn) override {
    pool_.enqueue([fn = std::move(fn)] {
      thread_local bool named = false;
      if (!named) {
        pthread_setname_np(pthread_self(), "rkg-http");
        named = true;
      }
      fn();
    });
  }
  void shutdown() override { pool_.shutdown(); }

 private:
  httplib::ThreadPool pool_;
};

}  // namespace

HttpServer::HttpServer(const ServerConfig& config, Endpoint& endpoint)
    : config_(config), endpoint_(endpoint), http_(std::make_unique<httplib::Server>()) {
  auto& s = *http_;
  int threads = config_.threads;
  s.new_task_queue = [threads] { return new NamedThreadPool(static_cast<size_t>(threads)); };
  s.set_payload_max_length(config_.maxBodyBytes);
  // cpp-httplib closes a keep-alive connection after 5 requests by default: a client then
  // pays a new TCP handshake (and a hand-over to another worker thread) every fifth request.
  s.set_keep_alive_max_count(static_cast<size_t>(config_.keepAliveRequests));
  s.set_socket_options([](socket_t sock) {
    int one = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  });
  s.set_exception_handler(
      [](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
        Reply r = errorReply(ep);
        log(LogLevel::Error, req.method + " " + req.path + ": " + r.body);
        apply(std::move(r), res);
      });
  // Errors httplib answers itself (no route, body too large, unparsable request) get a message.
  s.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty() || res.has_header("Content-Type")) return;
    std::string msg = res.status == 404   ? "no route " + req.path
                      : res.status == 413 ? "the request body is too large"
                      : res.status == 405 ? "method not allowed"
                                          : "bad request";
    apply(errorReply(res.status, msg), res);
  });
  s.set_logger([](const httplib::Request& req, const httplib::Response& res) {
    if (res.status >= 500)
      log(LogLevel::Warn, req.method + " " + req.path + " -> " + std::to_string(res.status));
    else if (logEnabled(LogLevel::Debug))
      log(LogLevel::Debug, req.method + " " + req.path + " -> " + std::to_string(res.status));
  });
  if (!config_.corsOrigin.empty()) {
    std::string origin = config_.corsOrigin;
    s.set_post_routing_handler([origin](const httplib::Request&, httplib::Response& res) {
      res.set_header("Access-Control-Allow-Origin", origin);
      res.set_header("Vary", "Origin");
    });
    s.Options(R"(/(sparql|data))", [](const httplib::Request&, httplib::Response& res) {
      res.status = 204;
      res.set_header("Access-Control-Allow-Methods", "GET, HEAD, POST, PUT, DELETE, OPTIONS");
      res.set_header("Access-Control-Allow-Headers", "Authorization, Content-Type, Accept");
      res.set_header("Access-Control-Max-Age", "600");
    });
  }
  auto sparql = [this](const httplib::Request& req, httplib::Response& res) {
    apply(endpoint_.sparql(toRequest(req)), res);
  };
  auto data = [this](const httplib::Request& req, httplib::Response& res) {
    apply(endpoint_.graphStore(toRequest(req)), res);
  };
  s.Get("/sparql", sparql)
      .Post("/sparql", sparql)
      .Put("/sparql", sparql)
      .Delete("/sparql", sparql)
      .Patch("/sparql", sparql);
  s.Get("/data", data)
      .Put("/data", data)
      .Post("/data", data)
      .Delete("/data", data)
      .Patch("/data", data);
  s.Get("/health", [this](const httplib::Request&, httplib::Response& res) {
    apply(endpoint_.health(), res);
  });
  s.Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
    apply(endpoint_.metrics(), res);
  });
  s.Get("/stats",
        [this](const httplib::Request&, httplib::Response& res) { apply(endpoint_.stats(), res); });
}

HttpServer::~HttpServer() = default;

void HttpServer::mountTasks(TaskRoutes& tasks) {
  auto& s = *http_;
  s.Post("/tasks", [&tasks](const httplib::Request& req, httplib::Response& res) {
    apply(tasks.submit(toRequest(req)), res);
  });
  s.Get("/tasks",
        [&tasks](const httplib::Request&, httplib::Response& res) { apply(tasks.list(), res); });
  s.Get(R"(/tasks/([^/]+))", [&tasks](const httplib::Request& req, httplib::Response& res) {
    apply(tasks.get(req.matches[1].str()), res);
  });
  s.Post(R"(/tasks/([^/]+)/cancel)", [&tasks](const httplib::Request& req, httplib::Response& res) {
    apply(tasks.cancel(toRequest(req), req.matches[1].str()), res);
  });
  s.Get(R"(/tasks/([^/]+)/events)", [&tasks](const httplib::Request& req, httplib::Response& res) {
    apply(tasks.events(req.matches[1].str()), res);
  });
}

bool HttpServer::bind() {
  bool ok;
  if (config_.port == 0) {
    port_ = http_->bind_to_any_port(config_.bind);
    ok = port_ > 0;
  } else {
    port_ = config_.port;
    ok = http_->bind_to_port(config_.bind, config_.port);
  }
  if (ok) raiseListenBacklog(port_);
  return ok;
}

void HttpServer::listen() { http_->listen_after_bind(); }

void HttpServer::stop() { http_->stop(); }

}  // namespace rkg::server
