// SPDX-License-Identifier: MIT
// The event-driven front end of rkgd's connections: idle and slow sockets wait in epoll, and a
// worker thread is taken only by a connection whose request head has arrived whole.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <vector>

namespace rkg::server::detail {

/// The limits of the front end (ServerConfig's connection options).
struct HubOptions {
  /// A connection with no request under way is closed after this (keep-alive idle timeout;
  /// also a new connection that sends nothing).
  std::chrono::milliseconds idleTimeout{5000};
  /// From a request's first byte to the end of its head (request line and headers); then 408.
  std::chrono::milliseconds headerTimeout{10000};
  /// A request head larger than this gets 431.
  std::size_t maxHeaderBytes = 64u << 10;
  /// A body larger than this (by its Content-Length) gets 413 before any of it is read.
  std::size_t maxBodyBytes = 64u << 20;
  /// Open connections of one client address; beyond, the address's oldest idle one is closed
  /// to make room, or the new one gets 503 when none is idle. 0: no cap.
  int maxPerClient = 256;
  /// Worker threads serving requests at once; started on demand, reaped when idle.
  int maxWorkers = 64;
  /// A worker idle this long ends (one stays).
  std::chrono::milliseconds workerIdle{30000};
  /// After a request, its worker waits this long for the client's next one on the same
  /// connection before handing the connection back to epoll: a busy client keeps its thread,
  /// as with a thread per connection, and pays no hand-over per request. 0: never.
  std::chrono::milliseconds linger{20};
};

/// What the front end's reading of a request head found.
struct HeadCheck {
  int status = 0;  ///< 0: hand the request to httplib; else answer this and close
  std::string message;
  /// Neither Content-Length nor Transfer-Encoding: the request has no body (RFC 9112 6.3),
  /// which the hub makes explicit with Content-Length: 0 (httplib 0.11 would read a body
  /// until the connection closes).
  bool noLength = false;
};

/// Checks a complete request head (up to and including the blank line) before any of its
/// body is read: Content-Length must be one decimal number (repeats must agree), not
/// beside Transfer-Encoding (400), and at most `maxBodyBytes` (413).
HeadCheck checkHead(std::string_view head, std::size_t maxBodyBytes);

/// What Accept-Encoding httplib is shown: "gzip" when the client accepts gzip (named, or by
/// "*", with q > 0), "" (no header: identity) otherwise. Debian's cpp-httplib is built with
/// Brotli and compresses every text and JSON reply at Brotli's quality 11 when the header
/// so much as contains "br" (a 64 KiB CSV answer: 344 ms instead of 23 ms), and gzips on
/// "gzip;q=0"; so no request reaches it with "br" or a refused coding.
std::string acceptedEncoding(std::string_view acceptEncoding);

/// Replaces the Accept-Encoding lines of the request head at the start of `input` (the
/// first `headLength` bytes) by one line "Accept-Encoding: gzip" or none
/// (acceptedEncoding); returns the head's new length.
std::size_t rewriteAcceptEncoding(std::string& input, std::size_t headLength);

/// The bytes of a JSON error answer that closes the connection.
std::string refusal(int status, const std::string& message, bool retryAfter = false);

/// The length of the request head at the start of `bytes` (through "\r\n\r\n"), 0 while it
/// is incomplete. Leading blank lines (allowed between requests) count as part of it.
std::size_t headLength(std::string_view bytes);

/// A connection handed to a worker: its socket and the bytes read from it so far (a whole
/// request head, perhaps more). The worker consumes bytes from `input` and puts back what
/// it read beyond its requests.
struct Connection {
  int fd = -1;
  std::string peer;            ///< the client's address ("local" for a Unix socket)
  std::string input;           ///< received, not yet consumed
  std::uint64_t requests = 0;  ///< requests served on it so far
  /// When the head of the request being served had arrived whole (a deadline counts from it).
  std::chrono::steady_clock::time_point headAt;
};

/// Accepted sockets come in through adopt(); the hub thread waits for their requests with
/// epoll, reading request heads without blocking, and hands each connection whose head is
/// complete to a worker, which calls `serve`. `serve` returns true to keep the connection
/// (it comes back to epoll, or is served again at once when its input holds another head),
/// false to close it. Idle, slow and surplus connections are closed by the hub; none of them
/// holds a worker.
class ConnectionHub {
 public:
  using Serve = std::function<bool(Connection&)>;

  struct Stats {
    std::uint64_t open = 0;     ///< connections held now
    std::uint64_t waiting = 0;  ///< of them in epoll (idle, or reading a head)
    std::uint64_t workers = 0;  ///< worker threads now
    std::uint64_t busy = 0;     ///< of them serving
    std::uint64_t accepted = 0;
    std::uint64_t idleClosed = 0;     ///< closed by the idle timeout
    std::uint64_t headTimeouts = 0;   ///< 408: the head did not arrive in time
    std::uint64_t refusedHeads = 0;   ///< 400/413/431 answered by the hub
    std::uint64_t evicted = 0;        ///< idle ones closed for a new one of the same address
    std::uint64_t refusedClient = 0;  ///< 503: the address had too many busy connections
  };

  ConnectionHub(HubOptions options, Serve serve);
  /// Stops (if not yet) and joins every thread.
  ~ConnectionHub();
  ConnectionHub(const ConnectionHub&) = delete;
  ConnectionHub& operator=(const ConnectionHub&) = delete;

  /// Takes an accepted socket (the hub closes it). Thread-safe.
  void adopt(int fd);
  /// Closes every waiting connection and waits for the workers to finish their requests;
  /// later adopt() calls close their socket at once.
  void stop();
  /// True once stop() began: a worker's `serve` should end its connection soon.
  bool stopping() const { return stopping_.load(std::memory_order_relaxed); }
  Stats stats() const;

  /// Checks the request head at the start of `c.input` (there must be one) and makes it
  /// ready for httplib (an explicit Content-Length: 0, Accept-Encoding rewritten by
  /// rewriteAcceptEncoding); a non-zero status in the result is to be answered instead.
  HeadCheck prepareHead(Connection& c) const;

 private:
  struct Conn;
  using Clock = std::chrono::steady_clock;

  void run();
  void onReadable(Conn& c);
  void dispatch(Conn& c);
  /// Answers `status` with a JSON message and closes the connection after the client's
  /// remaining bytes (or a short grace period).
  void refuse(Conn& c, int status, const std::string& message, bool retryAfter = false);
  void close(Conn& c);
  void sweep(Clock::time_point now);
  void makeRoomFor(const std::string& peer, Conn& incoming);
  void watch(Conn& c);
  void unwatch(Conn& c);
  void wake();
  /// Called by workers: the connection goes back to the hub (keep = false: close it).
  void giveBack(Conn* c, bool keep);
  void workerLoop();
  /// True when connections wait for a worker (a worker then does not linger).
  bool othersWaiting() const;
  /// Queues a connection for a worker, starting one if none is idle (mu_ held).
  void post(Conn* c);

  const HubOptions options_;
  const Serve serve_;
  int epoll_ = -1;
  int wakeFd_ = -1;
  std::atomic<bool> stopping_{false};
  std::thread thread_;

  mutable std::mutex mu_;
  std::unordered_map<int, std::unique_ptr<Conn>> conns_;  ///< by socket
  std::unordered_map<std::string, int> perClient_;        ///< open connections by address
  std::vector<int> adopted_;  ///< sockets adopted, not yet watched (hub thread takes them)
  std::vector<std::pair<Conn*, bool>> returned_;  ///< from workers: keep or close
  Stats stats_;
  std::uint64_t order_ = 0;  ///< counts connections beginning to wait (the hub thread's)

  // Workers.
  std::condition_variable workCv_;
  std::deque<Conn*> work_;  ///< connections with a request head, waiting for a worker
  std::vector<std::thread> workers_;
  std::vector<std::thread::id> finished_;  ///< workers that ended (idle), to be joined
  int idleWorkers_ = 0;
  int liveWorkers_ = 0;
};

}  // namespace rkg::server::detail
