// SPDX-License-Identifier: MIT
// Route registration, the connection front end, and the translation between httplib's
// request/response and ours.
#include "server/http_server.h"

#include "server/admin_routes.h"
#include "server/console_routes.h"
#if RKG_WITH_EXECUTOR
#include "server/robot_routes.h"
#include "server/task_routes.h"
#endif

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>

#include "server/detail/connection_hub.h"
#include "server/log.h"

namespace rkg::server {
namespace {

using Clock = std::chrono::steady_clock;

/// One request's view of its connection's socket, as httplib reads and writes it: the bytes
/// the front end read come first, then blocking receives (SO_RCVTIMEO slices) until the read
/// timeout, or the body deadline, passes. What httplib writes for a response is gathered and
/// sent once the response is complete, so a small reply is one send() of headers and body
/// (one segment, one wake-up of the client). Pending output also goes out before any receive
/// (a 100 Continue must reach the client before it sends the body) and past kFlushBytes.
class ConnectionStream final : public httplib::Stream {
 public:
  static constexpr std::size_t kFlushBytes = 64u << 10;
  /// The receive timeout of one blocking recv().
  static constexpr std::chrono::milliseconds kSlice{200};

  /// `readTimeout` bounds each wait for bytes, `bodyDeadline` all of them.
  ConnectionStream(detail::Connection& conn, std::chrono::milliseconds readTimeout,
                   Clock::time_point bodyDeadline)
      : conn_(conn), readTimeout_(readTimeout), bodyDeadline_(bodyDeadline) {
    in_.swap(conn_.input);
  }
  /// Puts the bytes read beyond this request back for the next one.
  ~ConnectionStream() override { conn_.input = in_.substr(begin_); }

  /// Sends what is pending; false when the client is gone.
  bool flush() {
    if (pending_.empty() || failed_) return !failed_;
    bool ok = sendAll(pending_.data(), pending_.size());
    pending_.clear();
    return ok;
  }
  /// True when a read failed because the body deadline passed.
  bool bodyTimedOut() const { return bodyTimedOut_; }
  /// When the request's head had arrived whole.
  Clock::time_point received() const { return conn_.headAt; }

  bool is_readable() const override {
    if (begin_ < in_.size()) return true;
    pollfd p{conn_.fd, POLLIN, 0};
    return ::poll(&p, 1, static_cast<int>(readTimeout_.count())) > 0;
  }
  bool is_writable() const override { return !failed_; }
  ssize_t read(char* ptr, size_t size) override {
    if (begin_ == in_.size()) {
      ssize_t n = fill();
      if (n <= 0) return n;  // 0: the client closed its side, as recv() says it
    }
    std::size_t n = std::min(size, in_.size() - begin_);
    std::memcpy(ptr, in_.data() + begin_, n);
    begin_ += n;
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, size_t size) override {
    if (failed_) return -1;
    if (pending_.size() + size <= kFlushBytes) {
      pending_.append(ptr, size);
      return static_cast<ssize_t>(size);
    }
    // Large: the pending bytes and these in one call, without copying these.
    iovec parts[2] = {{pending_.data(), pending_.size()}, {const_cast<char*>(ptr), size}};
    bool ok = sendAll(parts, 2);
    pending_.clear();
    return ok ? static_cast<ssize_t>(size) : -1;
  }
  // httplib asks for both addresses on every request: once per connection is enough.
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    if (remotePort_ < 0) address(::getpeername, remoteIp_, remotePort_);
    ip = remoteIp_;
    port = remotePort_;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    if (localPort_ < 0) address(::getsockname, localIp_, localPort_);
    ip = localIp_;
    port = localPort_;
  }
  socket_t socket() const override { return conn_.fd; }

 private:
  /// Reads into the buffer, waiting up to the read timeout (and no later than the body
  /// deadline). Pending output is sent first. Returns bytes read, 0 at the end.
  ssize_t fill() {
    if (!flush()) return -1;
    in_.resize(16384);
    begin_ = 0;
    auto deadline = std::min(Clock::now() + readTimeout_, bodyDeadline_);
    for (;;) {
      ssize_t n = ::recv(conn_.fd, in_.data(), in_.size(), 0);
      if (n >= 0) {
        in_.resize(static_cast<std::size_t>(n));
        return n;
      }
      if (errno == EINTR) continue;
      if ((errno != EAGAIN && errno != EWOULDBLOCK) || Clock::now() >= deadline) {
        bodyTimedOut_ = Clock::now() >= bodyDeadline_;
        in_.clear();
        return -1;
      }
    }
  }
  bool sendAll(const char* data, std::size_t size) {
    iovec part{const_cast<char*>(data), size};
    return sendAll(&part, 1);
  }
  bool sendAll(iovec* parts, int count) {
    while (count > 0) {
      msghdr msg{};
      msg.msg_iov = parts;
      msg.msg_iovlen = static_cast<std::size_t>(count);
      ssize_t n = ::sendmsg(conn_.fd, &msg, MSG_NOSIGNAL);
      if (n < 0) {
        if (errno == EINTR) continue;
        failed_ = true;  // gone, or the send timeout passed
        return false;
      }
      auto left = static_cast<std::size_t>(n);
      while (count > 0 && left >= parts->iov_len) {
        left -= parts->iov_len;
        ++parts;
        --count;
      }
      if (count > 0) {
        parts->iov_base = static_cast<char*>(parts->iov_base) + left;
        parts->iov_len -= left;
      }
    }
    return true;
  }
  template <class Query>
  void address(Query query, std::string& ip, int& port) const {
    sockaddr_storage addr{};
    socklen_t len = sizeof addr;
    ip.clear();
    port = 0;
    if (query(conn_.fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return;
    char buf[INET6_ADDRSTRLEN] = {};
    if (addr.ss_family == AF_INET) {
      auto* a = reinterpret_cast<sockaddr_in*>(&addr);
      ::inet_ntop(AF_INET, &a->sin_addr, buf, sizeof buf);
      port = ntohs(a->sin_port);
    } else if (addr.ss_family == AF_INET6) {
      auto* a = reinterpret_cast<sockaddr_in6*>(&addr);
      ::inet_ntop(AF_INET6, &a->sin6_addr, buf, sizeof buf);
      port = ntohs(a->sin6_port);
    }
    ip = buf;
  }

  detail::Connection& conn_;
  const std::chrono::milliseconds readTimeout_;
  const Clock::time_point bodyDeadline_;
  std::string in_;
  std::size_t begin_ = 0;
  std::string pending_;
  bool failed_ = false;
  bool bodyTimedOut_ = false;
  mutable std::string remoteIp_, localIp_;
  mutable int remotePort_ = -1, localPort_ = -1;
};

/// The request being served on this thread: a streamed reply sends each chunk at once
/// (Server-Sent Events must not wait in the gathered output), and a body reader tells a
/// body timeout from a malformed body.
thread_local ConnectionStream* currentConnection = nullptr;

detail::HubOptions hubOptions(const ServerConfig& c) {
  detail::HubOptions o;
  o.idleTimeout = std::chrono::milliseconds(c.keepAliveTimeoutMs);
  o.headerTimeout = std::chrono::milliseconds(c.headerTimeoutMs);
  o.maxHeaderBytes = c.maxHeaderBytes;
  o.maxBodyBytes = c.maxBodyBytes;
  o.maxPerClient = c.maxConnectionsPerClient;
  o.maxWorkers = c.threads;
  return o;
}

/// httplib's server with its connection handling replaced: accepted sockets go to the
/// connection hub (epoll; no thread per idle connection), which hands a connection to a
/// worker once a request head has arrived; the worker runs httplib's parsing, routing and
/// response writing for that request.
class Server final : public httplib::Server {
 public:
  explicit Server(const ServerConfig& config)
      : config_(config),
        hub_(hubOptions(config), [this](detail::Connection& c) { return serve(c); }) {
    // httplib's accept loop runs our process_and_close_socket() for each socket through
    // this queue; it only hands the socket to the hub, so it runs inline.
    new_task_queue = [this] { return new HubQueue(hub_); };
  }
  detail::ConnectionHub& hub() { return hub_; }

  bool serveBytes(int fd, std::string bytes) {
    detail::Connection conn;
    conn.fd = fd;
    conn.peer = "local";
    conn.input = std::move(bytes);
    bool any = false;
    while (detail::headLength(conn.input) > 0) {
      any = true;
      detail::HeadCheck check = hub_.prepareHead(conn);
      if (check.status != 0) {
        const std::string reply = detail::refusal(check.status, check.message);
        [[maybe_unused]] ssize_t n = ::send(fd, reply.data(), reply.size(), MSG_NOSIGNAL);
        break;
      }
      if (!serve(conn)) break;
    }
    return any;
  }

 private:
  class HubQueue final : public httplib::TaskQueue {
   public:
    explicit HubQueue(detail::ConnectionHub& hub) : hub_(hub) {}
    void enqueue(std::function<void()> fn) override { fn(); }
    void shutdown() override { hub_.stop(); }

   private:
    detail::ConnectionHub& hub_;
  };

  bool process_and_close_socket(socket_t sock) override {
    int one = 1;
    setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    timeval slice{
        0, static_cast<suseconds_t>(std::chrono::microseconds(ConnectionStream::kSlice).count())};
    setsockopt(sock, SOL_SOCKET, SO_RCVTIMEO, &slice, sizeof slice);
    timeval sendTimeout{write_timeout_sec_, static_cast<suseconds_t>(write_timeout_usec_)};
    setsockopt(sock, SOL_SOCKET, SO_SNDTIMEO, &sendTimeout, sizeof sendTimeout);
    hub_.adopt(sock);
    return true;
  }

  /// One request on a worker thread; true keeps the connection open.
  bool serve(detail::Connection& conn) {
    const bool last =
        ++conn.requests >= static_cast<std::uint64_t>(config_.keepAliveRequests) || hub_.stopping();
    ConnectionStream stream(conn, std::chrono::milliseconds(config_.readTimeoutMs),
                            Clock::now() + std::chrono::milliseconds(config_.bodyTimeoutMs));
    currentConnection = &stream;
    bool closed = false;
    bool ok = process_request(stream, last, closed, nullptr);
    currentConnection = nullptr;
    return stream.flush() && ok && !closed && !last;
  }

  const ServerConfig& config_;
  detail::ConnectionHub hub_;
};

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
        stream([&](std::string_view c) {
          return sink.write(c.data(), c.size()) &&
                 (currentConnection == nullptr || currentConnection->flush());
        });
      } catch (const std::exception& e) {
        // The headers are gone: the answer ends without its final chunk and the connection
        // closes, which the client sees as an incomplete answer.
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

/// A route with a request body. The body is read through a content reader because httplib's
/// own reading caps form-encoded bodies at 8 KiB (a constant compiled into Debian's library)
/// whatever the payload limit; a content reader obeys the payload limit, max-body-bytes.
template <class Route>
httplib::Server::HandlerWithContentReader withBody(Route route) {
  return [route](const httplib::Request& req, httplib::Response& res,
                 const httplib::ContentReader& content) {
    HttpRequest r = toRequest(req);
    auto append = [&r](const char* data, size_t n) {
      r.body.append(data, n);
      return true;
    };
    // A multipart/form-data body (the Graph Store's multipart POST) arrives as its parts,
    // each a header (name, file name, Content-Type) followed by its bytes.
    const bool read =
        req.is_multipart_form_data()
            ? content(
                  [&r](const httplib::MultipartFormData& part) {
                    r.parts.push_back({part.name, part.filename, part.content_type, {}});
                    return true;
                  },
                  [&r](const char* data, size_t n) {
                    if (r.parts.empty()) return false;
                    r.parts.back().content.append(data, n);
                    return true;
                  })
            : content(append);
    if (!read) {
      const bool late = currentConnection != nullptr && currentConnection->bodyTimedOut();
      apply(late ? errorReply(408, "the request body did not arrive within body-timeout-ms")
            : res.status == 413 ? errorReply(413, "the request body is too large (max-body-bytes)")
                                : errorReply(400, "the request body could not be read"),
            res);
      res.set_header("Connection", "close");  // the rest of the body is not read
      return;
    }
    apply(route(r), res);
  };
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

}  // namespace

HttpServer::HttpServer(const ServerConfig& config, Endpoint& endpoint)
    : config_(config), endpoint_(endpoint), http_(std::make_unique<Server>(config)) {
  auto& s = *http_;
  s.set_payload_max_length(config_.maxBodyBytes);
  s.set_socket_options([](socket_t sock) {
    int one = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  });
  // A handler that throws answers with the mapped status and never takes the server down.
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
  auto sparql = [this](const HttpRequest& r) {
    return endpoint_.sparql(r, currentConnection ? currentConnection->received() : Clock::now());
  };
  auto data = [this](const HttpRequest& r) { return endpoint_.graphStore(r); };
  auto noBody = [](auto route) {
    return [route](const httplib::Request& req, httplib::Response& res) {
      apply(route(toRequest(req)), res);
    };
  };
  s.Get("/sparql", noBody(sparql))
      .Post("/sparql", withBody(sparql))
      .Put("/sparql", withBody(sparql))
      .Delete("/sparql", withBody(sparql))
      .Patch("/sparql", withBody(sparql));
  s.Get("/data", noBody(data))
      .Put("/data", withBody(data))
      .Post("/data", withBody(data))
      .Delete("/data", withBody(data))
      .Patch("/data", withBody(data));
  s.Get("/health", [this](const httplib::Request&, httplib::Response& res) {
    apply(endpoint_.health(), res);
  });
  s.Get("/metrics", [this](const httplib::Request&, httplib::Response& res) {
    apply(endpoint_.metrics(), res);
  });
  s.Get("/stats",
        [this](const httplib::Request&, httplib::Response& res) { apply(endpoint_.stats(), res); });
  s.Get("/ui/api/statuses", [this](const httplib::Request& req, httplib::Response& res) {
    apply(consoleStatuses(endpoint_.store(), toRequest(req)), res);
  });
  s.Get("/ui/api/graph", [this](const httplib::Request& req, httplib::Response& res) {
    apply(consoleGraph(endpoint_.store(), toRequest(req)), res);
  });
  s.Get(R"(/|/ui(/.*)?)", [](const httplib::Request& req, httplib::Response& res) {
    apply(consoleReply(toRequest(req)), res);
  });
}

HttpServer::~HttpServer() = default;

#if RKG_WITH_EXECUTOR
void HttpServer::mountTasks(TaskRoutes& tasks) {
  auto& s = *http_;
  s.Post("/tasks", withBody([&tasks](const HttpRequest& r) { return tasks.submit(r); }));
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
#endif

void HttpServer::mountAdmin(AdminRoutes& admin) {
  auto& s = *http_;
  s.Post("/admin/backup", withBody([&admin](const HttpRequest& r) { return admin.backup(r); }));
  s.Post("/admin/prune", withBody([&admin](const HttpRequest& r) { return admin.prune(r); }));
}

void HttpServer::addMetrics(Metrics& metrics) {
  detail::ConnectionHub& hub = static_cast<Server&>(*http_).hub();
  using Stats = detail::ConnectionHub::Stats;
  auto gauge = [&](const char* family, const char* help, std::uint64_t Stats::*field,
                   bool counter = false) {
    auto read = [&hub, field] { return static_cast<double>(hub.stats().*field); };
    if (counter)
      metrics.addCounter(family, help, read);
    else
      metrics.addGauge(family, help, read);
  };
  gauge("rkg_http_connections", "Open client connections.", &Stats::open);
  gauge("rkg_http_connections_waiting",
        "Connections waiting in epoll (idle, or their request head still arriving).",
        &Stats::waiting);
  gauge("rkg_http_workers", "HTTP worker threads.", &Stats::workers);
  gauge("rkg_http_workers_busy", "HTTP worker threads serving a request.", &Stats::busy);
  gauge("rkg_http_connections_accepted_total", "Connections accepted.", &Stats::accepted, true);
  gauge("rkg_http_idle_closed_total", "Connections closed by keep-alive-timeout-ms.",
        &Stats::idleClosed, true);
  gauge("rkg_http_head_timeouts_total", "408s: a request head missed header-timeout-ms.",
        &Stats::headTimeouts, true);
  gauge("rkg_http_refused_heads_total",
        "Request heads refused before any body was read (bad or too large Content-Length, "
        "head too large).",
        &Stats::refusedHeads, true);
  gauge("rkg_http_evicted_total",
        "Idle connections closed to make room for a new one of the same client address.",
        &Stats::evicted, true);
  gauge("rkg_http_refused_client_total",
        "503s: a client address had max-connections-per-client busy connections.",
        &Stats::refusedClient, true);
}

bool HttpServer::serveBytes(int fd, std::string bytes) {
  return static_cast<Server&>(*http_).serveBytes(fd, std::move(bytes));
}

#if RKG_WITH_EXECUTOR
void HttpServer::mountRobot(RobotRoutes& robot) {
  auto& s = *http_;
  s.Get("/robot",
        [&robot](const httplib::Request&, httplib::Response& res) { apply(robot.state(), res); });
  s.Post("/robot/stop", [&robot](const httplib::Request& req, httplib::Response& res) {
    apply(robot.stop(toRequest(req)), res);
  });
  s.Post("/robot/reset", [&robot](const httplib::Request& req, httplib::Response& res) {
    apply(robot.reset(toRequest(req)), res);
  });
  s.Get("/robot/camera.jpg",
        [&robot](const httplib::Request&, httplib::Response& res) { apply(robot.camera(), res); });
  s.Get("/robot/servo",
        [&robot](const httplib::Request&, httplib::Response& res) { apply(robot.servo(), res); });
  s.Post(R"(/robot/test/([a-z]+))", [&robot](const httplib::Request& req, httplib::Response& res) {
    apply(robot.testHook(toRequest(req), req.matches[1].str()), res);
  });
}
#endif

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
