// SPDX-License-Identifier: MIT
// The connection front end over real loopback sockets: requests reach a worker once their
// head is whole, idle and slow connections hold none and are closed on time, bad heads are
// answered by the hub, and the per-address cap makes room by closing the oldest idle one.
#include "server/detail/connection_hub.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace rkg::server::detail {
namespace {

using namespace std::chrono_literals;

/// A loopback listener whose accepted sockets go to a hub.
class Fixture : public ::testing::Test {
 protected:
  void start(HubOptions options) {
    hub_ = std::make_unique<ConnectionHub>(options, [this](Connection& c) {
      const std::size_t head = headLength(c.input);
      if (head == 0) return false;
      {
        std::lock_guard lock(mu_);
        lastHead_ = c.input.substr(0, head);
      }
      c.input.erase(0, head);
      ++served_;
      const std::string reply = "HTTP/1.1 200 OK\r\nContent-Length: 2\r\n\r\nok";
      return ::send(c.fd, reply.data(), reply.size(), MSG_NOSIGNAL) ==
             static_cast<ssize_t>(reply.size());
    });
    listener_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ASSERT_EQ(::bind(listener_, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ASSERT_EQ(::listen(listener_, 4096), 0);
    socklen_t len = sizeof addr;
    ::getsockname(listener_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
    acceptor_ = std::thread([this] {
      for (;;) {
        int fd = ::accept(listener_, nullptr, nullptr);
        if (fd < 0) return;
        hub_->adopt(fd);
      }
    });
  }
  void TearDown() override {
    if (listener_ >= 0) {
      ::shutdown(listener_, SHUT_RDWR);
      ::close(listener_);
    }
    if (acceptor_.joinable()) acceptor_.join();
    hub_.reset();
    for (int fd : clients_) ::close(fd);
  }
  int connect() {
    int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = htons(static_cast<std::uint16_t>(port_));
    EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    clients_.push_back(fd);
    return fd;
  }
  static void send(int fd, const std::string& bytes) {
    ASSERT_EQ(::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(bytes.size()));
  }
  /// What arrives within `wait`, until the peer closes or `bytes` are there.
  static std::string receive(int fd, std::chrono::milliseconds wait, std::size_t bytes = 1 << 20,
                             bool* closed = nullptr) {
    std::string out;
    auto deadline = std::chrono::steady_clock::now() + wait;
    while (out.size() < bytes) {
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      pollfd p{fd, POLLIN, 0};
      if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
      char buf[4096];
      ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n <= 0) {
        if (closed) *closed = true;
        break;
      }
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }
  static constexpr const char* kGet = "GET / HTTP/1.1\r\nHost: x\r\n\r\n";
  static constexpr const char* kOk = "HTTP/1.1 200 OK\r\nContent-Length: 2\r\n\r\nok";

  std::string lastHead() {
    std::lock_guard lock(mu_);
    return lastHead_;
  }

  std::unique_ptr<ConnectionHub> hub_;
  std::atomic<int> served_{0};
  std::mutex mu_;
  std::string lastHead_;
  int listener_ = -1;
  int port_ = 0;
  std::thread acceptor_;
  std::vector<int> clients_;
};

TEST(HeadTest, LengthAndChecks) {
  EXPECT_EQ(headLength("GET / HTTP/1.1\r\nHost: x\r\n"), 0u);
  EXPECT_EQ(headLength("GET / HTTP/1.1\r\n\r\nbody"), 18u);
  EXPECT_EQ(headLength("\r\n\r\nGET / HTTP/1.1\r\n\r\n"), 22u);
  auto status = [](const std::string& headers, std::size_t max = 1000) {
    return checkHead("POST / HTTP/1.1\r\n" + headers + "\r\n", max).status;
  };
  EXPECT_EQ(status("Content-Length: 10\r\n"), 0);
  EXPECT_EQ(status("content-length:  10 \r\n"), 0);
  EXPECT_EQ(status("Content-Length: -1\r\n"), 400);
  EXPECT_EQ(status("Content-Length: abc\r\n"), 400);
  EXPECT_EQ(status("Content-Length: 99999999999999999999999\r\n"), 400);
  EXPECT_EQ(status("Content-Length: 1, 1\r\n"), 400);
  EXPECT_EQ(status("Content-Length: 5\r\nContent-Length: 6\r\n"), 400);
  EXPECT_EQ(status("Content-Length: 5\r\nTransfer-Encoding: chunked\r\n"), 400);
  EXPECT_EQ(status("Content-Length: 1001\r\n"), 413);
  EXPECT_NE(checkHead("POST / HTTP/1.1\r\nContent-Length: 1001\r\n\r\n", 1000)
                .message.find("max-body-bytes 1000"),
            std::string::npos);
}

TEST(HeadTest, AcceptEncodingOffersHttplibGzipOrNothing) {
  // Debian's httplib would compress at Brotli quality 11 on any "br" in the header.
  EXPECT_EQ(acceptedEncoding("br"), "");
  EXPECT_EQ(acceptedEncoding("br, gzip"), "gzip");
  EXPECT_EQ(acceptedEncoding("gzip, deflate, br"), "gzip");
  EXPECT_EQ(acceptedEncoding("GZIP"), "gzip");
  EXPECT_EQ(acceptedEncoding("x-gzip"), "gzip");
  EXPECT_EQ(acceptedEncoding("gzip;q=0"), "");
  EXPECT_EQ(acceptedEncoding("gzip; q=0.000, br"), "");
  EXPECT_EQ(acceptedEncoding("gzip; q=0.5"), "gzip");
  EXPECT_EQ(acceptedEncoding("*"), "gzip");
  EXPECT_EQ(acceptedEncoding("*;q=0"), "");
  EXPECT_EQ(acceptedEncoding("gzip;q=0, *"), "");  // gzip named: its own q counts
  EXPECT_EQ(acceptedEncoding("identity"), "");
  EXPECT_EQ(acceptedEncoding(""), "");

  auto rewrite = [](std::string head) {
    const std::size_t n = rewriteAcceptEncoding(head, headLength(head));
    EXPECT_EQ(n, headLength(head));
    return head;
  };
  EXPECT_EQ(rewrite("GET / HTTP/1.1\r\nHost: x\r\nAccept-Encoding: br, gzip\r\nA: b\r\n\r\nbody"),
            "GET / HTTP/1.1\r\nHost: x\r\nA: b\r\nAccept-Encoding: gzip\r\n\r\nbody");
  EXPECT_EQ(rewrite("GET / HTTP/1.1\r\naccept-encoding: br\r\n\r\n"), "GET / HTTP/1.1\r\n\r\n");
  EXPECT_EQ(rewrite("GET / HTTP/1.1\r\nAccept-Encoding: br\r\nAccept-Encoding: gzip\r\n\r\n"),
            "GET / HTTP/1.1\r\nAccept-Encoding: gzip\r\n\r\n");
  EXPECT_EQ(rewrite("\r\nGET / HTTP/1.1\r\nAccept-Encoding: br\r\nHost: x\r\n\r\n"),
            "\r\nGET / HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(rewrite("GET / HTTP/1.1\r\nHost: x\r\n\r\nAccept-Encoding: br\r\n"),
            "GET / HTTP/1.1\r\nHost: x\r\n\r\nAccept-Encoding: br\r\n");  // body untouched
}

TEST_F(Fixture, ServesARequestAndKeepsTheConnection) {
  start({});
  int fd = connect();
  send(fd, kGet);
  EXPECT_EQ(receive(fd, 5s, std::strlen(kOk)), kOk);
  send(fd, kGet);
  EXPECT_EQ(receive(fd, 5s, std::strlen(kOk)), kOk);
  EXPECT_EQ(served_, 2);
}

TEST_F(Fixture, ABodylessRequestGetsAnExplicitLength) {
  start({});
  int fd = connect();
  send(fd, "POST / HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(receive(fd, 5s, std::strlen(kOk)), kOk);
  EXPECT_EQ(lastHead(), "POST / HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\n\r\n");
  send(fd, "POST / HTTP/1.1\r\nContent-Length: 2\r\n\r\n");
  EXPECT_EQ(receive(fd, 5s, std::strlen(kOk)), kOk);
  EXPECT_EQ(lastHead(), "POST / HTTP/1.1\r\nContent-Length: 2\r\n\r\n");
}

TEST_F(Fixture, PipelinedRequestsAreAllServed) {
  start({});
  int fd = connect();
  send(fd, std::string(kGet) + kGet + kGet);
  EXPECT_EQ(receive(fd, 5s, 3 * std::strlen(kOk)), std::string(kOk) + kOk + kOk);
}

TEST_F(Fixture, IdleConnectionsHoldNoWorker) {
  HubOptions o;
  o.maxWorkers = 2;
  o.maxPerClient = 0;  // all come from 127.0.0.1
  o.linger = 0ms;
  start(o);
  for (int i = 0; i < 300; ++i) connect();  // never send anything
  int slow = connect();
  send(slow, "GET / HTTP/1.1\r\n");  // an unfinished head
  int fd = connect();
  auto begin = std::chrono::steady_clock::now();
  send(fd, kGet);
  EXPECT_EQ(receive(fd, 5s, std::strlen(kOk)), kOk);
  EXPECT_LT(std::chrono::steady_clock::now() - begin, 1s);
  auto s = hub_->stats();
  EXPECT_GE(s.open, 302u);
  EXPECT_LE(s.workers, 1u);
}

TEST_F(Fixture, IdleConnectionIsClosedAfterTheIdleTimeout) {
  HubOptions o;
  o.idleTimeout = 200ms;
  start(o);
  int fd = connect();
  bool closed = false;
  auto begin = std::chrono::steady_clock::now();
  EXPECT_EQ(receive(fd, 3s, 1, &closed), "");
  EXPECT_TRUE(closed);
  EXPECT_LT(std::chrono::steady_clock::now() - begin, 2s);
  EXPECT_EQ(hub_->stats().idleClosed, 1u);
}

TEST_F(Fixture, SlowHeadGets408) {
  HubOptions o;
  o.headerTimeout = 200ms;
  start(o);
  int fd = connect();
  send(fd, "GET / HTTP/1.1\r\nHost:");
  bool closed = false;
  std::string reply = receive(fd, 3s, 1 << 20, &closed);
  EXPECT_EQ(reply.rfind("HTTP/1.1 408 ", 0), 0u) << reply;
  EXPECT_TRUE(closed);
  EXPECT_EQ(served_, 0);
}

TEST_F(Fixture, BadHeadsAreAnsweredWithoutAWorker) {
  HubOptions o;
  o.maxBodyBytes = 1000;
  o.maxHeaderBytes = 4096;
  start(o);
  struct Case {
    std::string bytes;
    const char* status;
  } cases[] = {
      {"POST / HTTP/1.1\r\nContent-Length: -1\r\n\r\n", "400"},
      {"POST / HTTP/1.1\r\nContent-Length: 5000\r\n\r\n", "413"},
      {"GET /" + std::string(5000, 'a'), "431"},
  };
  for (const auto& c : cases) {
    int fd = connect();
    auto begin = std::chrono::steady_clock::now();
    send(fd, c.bytes);
    std::string reply = receive(fd, 3s);
    EXPECT_EQ(reply.rfind(std::string("HTTP/1.1 ") + c.status, 0), 0u) << reply;
    EXPECT_NE(reply.find("\"error\""), std::string::npos) << reply;
    EXPECT_LT(std::chrono::steady_clock::now() - begin, 1s);
  }
  EXPECT_EQ(served_, 0);
}

TEST_F(Fixture, TheCapPerAddressClosesTheOldestIdleConnection) {
  HubOptions o;
  o.maxPerClient = 3;
  start(o);
  int first = connect();
  std::this_thread::sleep_for(50ms);
  connect();
  connect();
  std::this_thread::sleep_for(50ms);
  int fourth = connect();
  bool closed = false;
  EXPECT_EQ(receive(first, 3s, 1, &closed), "");
  EXPECT_TRUE(closed) << "the oldest idle connection makes room";
  send(fourth, kGet);
  EXPECT_EQ(receive(fourth, 5s, std::strlen(kOk)), kOk);
  EXPECT_EQ(hub_->stats().evicted, 1u);
}

TEST_F(Fixture, StopClosesWaitingConnections) {
  start({});
  int fd = connect();
  std::this_thread::sleep_for(50ms);
  hub_->stop();
  bool closed = false;
  receive(fd, 3s, 1, &closed);
  EXPECT_TRUE(closed);
}

}  // namespace
}  // namespace rkg::server::detail
