// SPDX-License-Identifier: MIT
// Route registration and the translation between httplib's request/response and ours.
#include "server/http_server.h"

#include "server/console_routes.h"
#include "server/task_routes.h"

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <pthread.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>

#include "server/log.h"

namespace rkg::server {
namespace {

/// One connection's socket as httplib sees it, without the two polls httplib makes before
/// every send and every receive: receives block (SO_RCVTIMEO slices, so that a stopping server
/// is noticed), and what httplib writes for a response is gathered and sent once the response
/// is complete, so a small reply is one send() of headers and body together (one segment,
/// one wake-up of the client). Pending output also goes out before any receive (a 100
/// Continue must reach the client before it sends the body) and when it passes kFlushBytes.
class ConnectionStream final : public httplib::Stream {
 public:
  static constexpr std::size_t kFlushBytes = 64u << 10;
  /// The receive timeout of one blocking recv(): how soon a stopping server is noticed.
  static constexpr std::chrono::milliseconds kSlice{200};

  ConnectionStream(int fd, std::chrono::milliseconds readTimeout,
                   const std::atomic<socket_t>& listening)
      : fd_(fd), readTimeout_(readTimeout), listening_(listening) {}

  /// Waits until a request's first bytes arrive: false when the client closed the connection,
  /// `idle` passed or the server stops.
  bool waitForRequest(std::chrono::milliseconds idle) {
    if (begin_ < end_) return true;
    return fill(idle, true) > 0;
  }
  /// Sends what is pending; false when the client is gone.
  bool flush() {
    if (pending_.empty() || failed_) return !failed_;
    bool ok = sendAll(pending_.data(), pending_.size());
    pending_.clear();
    return ok;
  }

  bool is_readable() const override {
    if (begin_ < end_) return true;
    pollfd p{fd_, POLLIN, 0};
    return ::poll(&p, 1, static_cast<int>(readTimeout_.count())) > 0;
  }
  bool is_writable() const override { return !failed_; }
  ssize_t read(char* ptr, size_t size) override {
    if (size == 1 && begin_ < end_) {  // httplib reads the request line and headers bytewise
      *ptr = in_[begin_++];
      return 1;
    }
    if (begin_ == end_) {
      ssize_t n = fill(readTimeout_, false);
      if (n <= 0) return n;  // 0: the client closed its side, as recv() says it
    }
    std::size_t n = std::min(size, end_ - begin_);
    std::memcpy(ptr, in_ + begin_, n);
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
  socket_t socket() const override { return fd_; }

 private:
  /// Reads into the buffer, waiting up to `timeout` (and, with `stopWatch`, giving up when
  /// the server stops). Pending output is sent first. Returns bytes read, 0 at the end.
  ssize_t fill(std::chrono::milliseconds timeout, bool stopWatch) {
    if (!flush()) return -1;
    begin_ = end_ = 0;
    auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      ssize_t n = ::recv(fd_, in_, sizeof in_, 0);
      if (n >= 0) {
        end_ = static_cast<std::size_t>(n);
        return n;
      }
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) return -1;
      if (std::chrono::steady_clock::now() >= deadline) return -1;
      if (stopWatch && listening_ == INVALID_SOCKET) return -1;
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
      ssize_t n = ::sendmsg(fd_, &msg, MSG_NOSIGNAL);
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
    if (query(fd_, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return;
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

  const int fd_;
  const std::chrono::milliseconds readTimeout_;
  const std::atomic<socket_t>& listening_;
  char in_[16384];
  std::size_t begin_ = 0, end_ = 0;
  std::string pending_;
  bool failed_ = false;
  mutable std::string remoteIp_, localIp_;
  mutable int remotePort_ = -1, localPort_ = -1;
};

/// The connection being served on this thread: a streamed reply sends each chunk at once
/// (Server-Sent Events must not wait in the gathered output).
thread_local ConnectionStream* currentConnection = nullptr;

/// httplib's server with its connection loop replaced (httplib's own polls the socket before
/// every send and receive, sends headers and body apart, and asks for both addresses on
/// every request); parsing, routing and response writing stay httplib's.
class Server final : public httplib::Server {
 private:
  bool process_and_close_socket(socket_t sock) override {
    int one = 1;
    setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    timeval slice{
        0, static_cast<suseconds_t>(std::chrono::microseconds(ConnectionStream::kSlice).count())};
    setsockopt(sock, SOL_SOCKET, SO_RCVTIMEO, &slice, sizeof slice);
    timeval sendTimeout{write_timeout_sec_, static_cast<suseconds_t>(write_timeout_usec_)};
    setsockopt(sock, SOL_SOCKET, SO_SNDTIMEO, &sendTimeout, sizeof sendTimeout);
    auto readTimeout =
        std::chrono::milliseconds(read_timeout_sec_ * 1000 + read_timeout_usec_ / 1000);
    bool ret = false;
    {
      ConnectionStream stream(sock, readTimeout, svr_sock_);
      currentConnection = &stream;
      auto idle = std::chrono::milliseconds(keep_alive_timeout_sec_ * 1000);
      for (std::size_t left = keep_alive_max_count_;
           left > 0 && svr_sock_ != INVALID_SOCKET && stream.waitForRequest(idle); --left) {
        bool closed = false;
        ret = process_request(stream, left == 1, closed, nullptr);
        if (!stream.flush() || !ret || closed) break;
      }
      currentConnection = nullptr;
    }
    ::shutdown(sock, SHUT_RDWR);
    ::close(sock);
    return ret;
  }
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
    : config_(config), endpoint_(endpoint), http_(std::make_unique<Server>()) {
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
  s.Get(R"(/|/ui(/.*)?)", [](const httplib::Request& req, httplib::Response& res) {
    apply(consoleReply(toRequest(req)), res);
  });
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
