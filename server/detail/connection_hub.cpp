// SPDX-License-Identifier: MIT
// The connection front end: epoll for waiting connections, worker threads for requests.
#include "server/detail/connection_hub.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <optional>
#include <stdexcept>

namespace rkg::server::detail {
namespace {

/// How long a refused connection may still send (its body, say) before it is closed: closing
/// with unread input resets the connection, and the client may then never read the answer.
constexpr std::chrono::milliseconds kDrainGrace{2000};
/// How often the hub looks for timed-out connections.
constexpr int kSweepMillis = 100;
/// Bytes the hub reads from one connection per readiness event.
constexpr std::size_t kReadChunk = 16384;

const char* reason(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 408:
      return "Request Timeout";
    case 413:
      return "Content Too Large";
    case 431:
      return "Request Header Fields Too Large";
    case 503:
      return "Service Unavailable";
    default:
      return "Error";
  }
}

std::string peerOf(int fd) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if (::getpeername(fd, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return "unknown";
  char buf[INET6_ADDRSTRLEN] = {};
  if (addr.ss_family == AF_INET)
    ::inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(&addr)->sin_addr, buf, sizeof buf);
  else if (addr.ss_family == AF_INET6)
    ::inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6*>(&addr)->sin6_addr, buf, sizeof buf);
  else
    return "local";
  return buf;
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

/// Reads what is there without blocking; returns bytes appended, 0 when the peer closed, -1
/// when nothing is there (or on an error, with `failed`).
ssize_t readSome(int fd, std::string& into, bool& failed) {
  const std::size_t old = into.size();
  into.resize(old + kReadChunk);
  for (;;) {
    ssize_t n = ::recv(fd, into.data() + old, kReadChunk, MSG_DONTWAIT);
    if (n < 0 && errno == EINTR) continue;
    into.resize(old + (n > 0 ? static_cast<std::size_t>(n) : 0));
    failed = n < 0 && errno != EAGAIN && errno != EWOULDBLOCK;
    return n;
  }
}

}  // namespace

std::size_t headLength(std::string_view bytes) {
  std::size_t start = 0;
  while (bytes.substr(start, 2) == "\r\n") start += 2;  // blank lines before a request
  auto end = bytes.find("\r\n\r\n", start);
  return end == std::string_view::npos ? 0 : end + 4;
}

HeadCheck checkHead(std::string_view head, std::size_t maxBodyBytes) {
  std::optional<std::uint64_t> length;
  bool transferEncoding = false;
  std::size_t pos = head.find("\r\n");  // the request line is httplib's to judge
  while (pos != std::string_view::npos && pos + 2 < head.size()) {
    std::size_t next = head.find("\r\n", pos + 2);
    std::string_view line = head.substr(pos + 2, next - pos - 2);
    pos = next;
    auto colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    std::string_view name = line.substr(0, colon), value = trim(line.substr(colon + 1));
    if (equalsIgnoreCase(name, "transfer-encoding")) transferEncoding = true;
    if (!equalsIgnoreCase(name, "content-length")) continue;
    std::uint64_t n = 0;
    bool digits = !value.empty() && value.size() <= 19;
    for (char ch : value) digits = digits && ch >= '0' && ch <= '9';
    if (!digits) return {400, "bad Content-Length '" + std::string(value.substr(0, 40)) + "'"};
    for (char ch : value) n = n * 10 + static_cast<std::uint64_t>(ch - '0');
    if (length && *length != n) return {400, "Content-Length given twice with different values"};
    length = n;
  }
  if (length && transferEncoding)
    return {400, "a request has either Content-Length or Transfer-Encoding, not both"};
  if (length && *length > maxBodyBytes)
    return {413,
            "the request body is too large (max-body-bytes " + std::to_string(maxBodyBytes) + ")"};
  HeadCheck ok;
  ok.noLength = !length && !transferEncoding;
  return ok;
}

std::string acceptedEncoding(std::string_view acceptEncoding) {
  std::optional<bool> gzip, star;  // listed, and with q > 0
  std::string_view rest = acceptEncoding;
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    std::string_view item = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    const auto semi = item.find(';');
    const std::string_view name = trim(item.substr(0, semi));
    bool accepted = true;
    for (std::string_view params = semi == std::string_view::npos ? std::string_view{}
                                                                  : item.substr(semi + 1);
         !params.empty();) {
      const auto next = params.find(';');
      std::string_view param = trim(params.substr(0, next));
      params = next == std::string_view::npos ? std::string_view{} : params.substr(next + 1);
      if (param.size() < 2 || (param[0] != 'q' && param[0] != 'Q')) continue;
      param = trim(param.substr(1));
      if (param.empty() || param[0] != '=') continue;
      param = trim(param.substr(1));
      // q is 0, 0., 0.0.. (refused) or anything else (accepted), RFC 9110 12.4.2.
      bool zero = !param.empty() && param[0] == '0';
      for (std::size_t i = 1; zero && i < param.size(); ++i)
        zero = param[i] == '.' || param[i] == '0';
      accepted = !zero;
    }
    if (equalsIgnoreCase(name, "gzip") || equalsIgnoreCase(name, "x-gzip"))
      gzip = gzip.value_or(false) || accepted;
    else if (name == "*")
      star = star.value_or(false) || accepted;
  }
  return gzip.value_or(star.value_or(false)) ? "gzip" : "";
}

std::size_t rewriteAcceptEncoding(std::string& input, std::size_t headLength) {
  std::string value;
  bool found = false;
  std::size_t pos = 0;
  while (input.compare(pos, 2, "\r\n") == 0) pos += 2;  // blank lines before a request
  pos = input.find("\r\n", pos);                        // the end of the request line
  while (pos != std::string::npos && pos + 4 <= headLength) {
    const std::size_t start = pos + 2, end = input.find("\r\n", start);
    if (end == std::string::npos || end == start) break;  // the blank line ends the head
    std::string_view line(input.data() + start, end - start);
    const auto colon = line.find(':');
    if (colon != std::string_view::npos &&
        equalsIgnoreCase(trim(line.substr(0, colon)), "accept-encoding")) {
      if (found) value += ',';
      value += line.substr(colon + 1);
      found = true;
      input.erase(start, end + 2 - start);
      headLength -= end + 2 - start;
      continue;  // pos stays: the next line now starts at start
    }
    pos = end;
  }
  if (!found) return headLength;
  const std::string coding = acceptedEncoding(value);
  if (!coding.empty()) {
    const std::string line = "Accept-Encoding: " + coding + "\r\n";
    input.insert(headLength - 2, line);
    headLength += line.size();
  }
  return headLength;
}

struct ConnectionHub::Conn {
  enum class State { Waiting, Busy, Draining };
  Connection io;
  State state = State::Waiting;
  Clock::time_point since;      ///< entered its state
  std::uint64_t order = 0;      ///< when it last began to wait, as a count (oldest: smallest)
  Clock::time_point headStart;  ///< the first byte of the head being read (input not empty)
  bool watched = false;
};

ConnectionHub::ConnectionHub(HubOptions options, Serve serve)
    : options_(options), serve_(std::move(serve)) {
  epoll_ = ::epoll_create1(EPOLL_CLOEXEC);
  wakeFd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (epoll_ < 0 || wakeFd_ < 0) throw std::runtime_error("epoll: " + std::string(strerror(errno)));
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = wakeFd_;
  ::epoll_ctl(epoll_, EPOLL_CTL_ADD, wakeFd_, &ev);
  thread_ = std::thread([this] { run(); });
}

ConnectionHub::~ConnectionHub() {
  stop();
  ::close(wakeFd_);
  ::close(epoll_);
}

void ConnectionHub::adopt(int fd) {
  {
    std::lock_guard lock(mu_);
    if (!stopping_) {
      adopted_.push_back(fd);
      ++stats_.accepted;
      fd = -1;
    }
  }
  if (fd >= 0) {
    ::close(fd);
    return;
  }
  wake();
}

void ConnectionHub::stop() {
  if (stopping_.exchange(true)) {
    if (thread_.joinable()) thread_.join();
    return;
  }
  wake();
  if (thread_.joinable()) thread_.join();
  std::vector<std::thread> workers;
  {
    std::lock_guard lock(mu_);
    workers.swap(workers_);
  }
  workCv_.notify_all();
  for (auto& t : workers) t.join();
}

ConnectionHub::Stats ConnectionHub::stats() const {
  std::lock_guard lock(mu_);
  Stats s = stats_;
  s.open = conns_.size();
  s.waiting = 0;
  for (const auto& [fd, c] : conns_) s.waiting += c->state != Conn::State::Busy;
  s.workers = static_cast<std::uint64_t>(liveWorkers_);
  return s;
}

void ConnectionHub::wake() {
  std::uint64_t one = 1;
  [[maybe_unused]] ssize_t n = ::write(wakeFd_, &one, sizeof one);
}

void ConnectionHub::watch(Conn& c) {
  if (c.watched) return;
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = c.io.fd;
  c.watched = ::epoll_ctl(epoll_, EPOLL_CTL_ADD, c.io.fd, &ev) == 0;
}

void ConnectionHub::unwatch(Conn& c) {
  if (!c.watched) return;
  ::epoll_ctl(epoll_, EPOLL_CTL_DEL, c.io.fd, nullptr);
  c.watched = false;
}

void ConnectionHub::close(Conn& c) {
  unwatch(c);
  ::close(c.io.fd);
  if (auto it = perClient_.find(c.io.peer); it != perClient_.end() && --it->second <= 0)
    perClient_.erase(it);
  conns_.erase(c.io.fd);  // destroys c
}

std::string refusal(int status, const std::string& message, bool retryAfter) {
  std::string text;  // the message as a JSON string: the hub's messages quote client bytes
  for (unsigned char ch : message) {
    if (ch == '"' || ch == '\\') text += '\\';
    text += ch < 0x20 || ch > 0x7e ? '?' : static_cast<char>(ch);
  }
  const std::string body = "{\"error\":\"" + text + "\",\"status\":" + std::to_string(status) + "}";
  return "HTTP/1.1 " + std::to_string(status) + " " + reason(status) +
         "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
         "\r\nConnection: close\r\n" + (retryAfter ? "Retry-After: 1\r\n" : "") + "\r\n" + body;
}

void ConnectionHub::refuse(Conn& c, int status, const std::string& message, bool retryAfter) {
  const std::string reply = refusal(status, message, retryAfter);
  [[maybe_unused]] ssize_t n =
      ::send(c.io.fd, reply.data(), reply.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  ::shutdown(c.io.fd, SHUT_WR);
  c.io.input.clear();
  c.state = Conn::State::Draining;
  c.since = Clock::now();
  watch(c);
}

void ConnectionHub::makeRoomFor(const std::string& peer, Conn& incoming) {
  if (options_.maxPerClient <= 0 || perClient_[peer] <= options_.maxPerClient) return;
  Conn* oldest = nullptr;
  for (auto& [fd, c] : conns_)
    if (c.get() != &incoming && c->io.peer == peer && c->state == Conn::State::Waiting &&
        (oldest == nullptr || c->order < oldest->order))
      oldest = c.get();
  if (oldest != nullptr) {
    ++stats_.evicted;
    close(*oldest);
  } else {
    ++stats_.refusedClient;
    refuse(incoming, 503,
           "too many connections from " + peer + " (max-connections-per-client " +
               std::to_string(options_.maxPerClient) + ")",
           true);
  }
}

HeadCheck ConnectionHub::prepareHead(Connection& c) const {
  std::size_t head = headLength(c.input);
  HeadCheck check = checkHead(std::string_view(c.input).substr(0, head), options_.maxBodyBytes);
  c.headAt = Clock::now();
  if (check.status != 0) return check;
  head = rewriteAcceptEncoding(c.input, head);
  if (check.noLength) c.input.insert(head - 2, "Content-Length: 0\r\n");
  return check;
}

void ConnectionHub::dispatch(Conn& c) {
  HeadCheck check = prepareHead(c.io);
  if (check.status != 0) {
    ++stats_.refusedHeads;
    refuse(c, check.status, check.message);
    return;
  }
  unwatch(c);
  c.state = Conn::State::Busy;
  c.since = Clock::now();
  post(&c);
}

void ConnectionHub::onReadable(Conn& c) {
  bool failed = false;
  if (c.state == Conn::State::Draining) {
    std::string discard;
    if (readSome(c.io.fd, discard, failed) == 0 || failed) close(c);
    return;
  }
  const bool wasEmpty = c.io.input.empty();
  ssize_t n = readSome(c.io.fd, c.io.input, failed);
  if (n == 0 || failed) {
    close(c);
    return;
  }
  if (n < 0) return;
  if (wasEmpty) c.headStart = Clock::now();
  if (headLength(c.io.input) > 0) {
    dispatch(c);
  } else if (c.io.input.size() > options_.maxHeaderBytes) {
    ++stats_.refusedHeads;
    refuse(c, 431,
           "the request head is larger than " + std::to_string(options_.maxHeaderBytes) + " bytes");
  }
}

void ConnectionHub::sweep(Clock::time_point now) {
  std::vector<Conn*> idle, slow, drained;
  for (auto& [fd, c] : conns_) {
    if (c->state == Conn::State::Waiting && c->io.input.empty() &&
        now - c->since > options_.idleTimeout)
      idle.push_back(c.get());
    else if (c->state == Conn::State::Waiting && !c->io.input.empty() &&
             now - c->headStart > options_.headerTimeout)
      slow.push_back(c.get());
    else if (c->state == Conn::State::Draining && now - c->since > kDrainGrace)
      drained.push_back(c.get());
  }
  for (Conn* c : idle) {
    ++stats_.idleClosed;
    close(*c);
  }
  for (Conn* c : slow) {
    ++stats_.headTimeouts;
    refuse(*c, 408, "the request head did not arrive within the header timeout");
  }
  for (Conn* c : drained) close(*c);
}

void ConnectionHub::run() {
  pthread_setname_np(pthread_self(), "rkg-conn");
  std::vector<epoll_event> events(256);
  auto lastSweep = Clock::now();
  for (;;) {
    int n = ::epoll_wait(epoll_, events.data(), static_cast<int>(events.size()), kSweepMillis);
    const auto now = Clock::now();
    std::unique_lock lock(mu_);
    for (int fd : adopted_) {
      auto conn = std::make_unique<Conn>();
      conn->io.fd = fd;
      conn->io.peer = peerOf(fd);
      conn->since = now;
      conn->order = ++order_;
      Conn& c = *conn;
      conns_.emplace(fd, std::move(conn));
      ++perClient_[c.io.peer];
      watch(c);
      makeRoomFor(c.io.peer, c);
    }
    adopted_.clear();
    for (auto [c, keep] : returned_) {
      if (!keep || stopping_) {
        close(*c);
      } else {
        c->state = Conn::State::Waiting;
        c->since = c->headStart = now;
        c->order = ++order_;
        if (headLength(c->io.input) > 0)
          dispatch(*c);
        else
          watch(*c);
      }
    }
    returned_.clear();
    for (int i = 0; i < n; ++i) {
      const int fd = events[static_cast<std::size_t>(i)].data.fd;
      if (fd == wakeFd_) {
        std::uint64_t v;
        [[maybe_unused]] ssize_t r = ::read(wakeFd_, &v, sizeof v);
        continue;
      }
      auto it = conns_.find(fd);
      if (it != conns_.end() && it->second->state != Conn::State::Busy) onReadable(*it->second);
    }
    if (now - lastSweep >= std::chrono::milliseconds(kSweepMillis)) {
      sweep(now);
      lastSweep = now;
    }
    if (stopping_) {
      std::vector<Conn*> waiting;
      bool busy = false;
      for (auto& [fd, c] : conns_) {
        if (c->state == Conn::State::Busy)
          busy = true;
        else
          waiting.push_back(c.get());
      }
      for (Conn* c : waiting) close(*c);
      if (!busy) return;  // the workers have given back every connection
    }
    // Workers that ended (idle too long) are joined outside the lock.
    std::vector<std::thread> ended;
    for (auto id : finished_) {
      auto t = std::find_if(workers_.begin(), workers_.end(),
                            [id](const std::thread& w) { return w.get_id() == id; });
      if (t != workers_.end()) {
        ended.push_back(std::move(*t));
        workers_.erase(t);
      }
    }
    finished_.clear();
    lock.unlock();
    for (auto& t : ended) t.join();
  }
}

void ConnectionHub::post(Conn* c) {
  work_.push_back(c);
  if (idleWorkers_ < static_cast<int>(work_.size()) && liveWorkers_ < options_.maxWorkers) {
    ++liveWorkers_;
    workers_.emplace_back([this] { workerLoop(); });
  }
  workCv_.notify_one();
}

void ConnectionHub::giveBack(Conn* c, bool keep) {
  {
    std::lock_guard lock(mu_);
    returned_.emplace_back(c, keep);
  }
  wake();
}

bool ConnectionHub::othersWaiting() const {
  std::lock_guard lock(mu_);
  return !work_.empty();
}

void ConnectionHub::workerLoop() {
  pthread_setname_np(pthread_self(), "rkg-http");
  std::unique_lock lock(mu_);
  for (;;) {
    ++idleWorkers_;
    const bool woken =
        workCv_.wait_for(lock, options_.workerIdle, [&] { return stopping_ || !work_.empty(); });
    --idleWorkers_;
    if (work_.empty()) {
      if (stopping_ || (!woken && liveWorkers_ > 1)) {
        --liveWorkers_;
        if (!stopping_) finished_.push_back(std::this_thread::get_id());
        return;
      }
      continue;
    }
    Conn* c = work_.front();
    work_.pop_front();
    ++stats_.busy;
    lock.unlock();
    bool keep = true;
    for (bool ready = true; keep && ready;) {
      try {
        keep = serve_(c->io);
      } catch (...) {
        keep = false;
      }
      ready = false;
      if (!keep || stopping_) break;
      // Serve the client's next request here if it comes soon (and has a head that passes
      // the checks); otherwise the connection waits in epoll.
      if (headLength(c->io.input) == 0 && options_.linger.count() > 0 && !othersWaiting()) {
        pollfd p{c->io.fd, POLLIN, 0};
        if (::poll(&p, 1, static_cast<int>(options_.linger.count())) > 0) {
          bool failed = false;
          if (readSome(c->io.fd, c->io.input, failed) == 0 || failed) keep = false;
        }
      }
      // A head the checks refuse goes back to the hub, which answers it.
      ready = headLength(c->io.input) > 0 &&
              checkHead(std::string_view(c->io.input).substr(0, headLength(c->io.input)),
                        options_.maxBodyBytes)
                      .status == 0;
      if (ready) prepareHead(c->io);
    }
    giveBack(c, keep);
    lock.lock();
    --stats_.busy;
  }
}

}  // namespace rkg::server::detail
