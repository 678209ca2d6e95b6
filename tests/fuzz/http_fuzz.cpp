// SPDX-License-Identifier: MIT
// Raw HTTP requests into rkgd's router: the bytes are what a client sent on one connection.
// They go through the connection front end's head checks, httplib's parsing and routing, and
// rkgd's routes (SPARQL Protocol, Graph Store, health, metrics, stats) over a store in a
// temporary file, answered onto one end of a socket pair whose other end is drained. A crash,
// a sanitizer report, or a request that takes longer than libFuzzer's timeout is a finding;
// every answer must start with an HTTP status line.
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "query/update/engine_evaluator.h"
#include "server/config.h"
#include "server/endpoint.h"
#include "server/http_server.h"
#include "server/log.h"
#include "server/metrics.h"
#include "server/query_service.h"
#include "storage/quad_store.h"
#include "storage/writer_queue.h"

using namespace rkg;

namespace {

/// rkgd's request path over one store for the whole run, without a listener.
struct Rig {
  std::string dir;
  server::ServerConfig config;
  std::unique_ptr<storage::QuadStore> store;
  std::unique_ptr<storage::WriterQueue> writer;
  std::unique_ptr<server::QueryService> queries;
  std::unique_ptr<query::update::PatternEvaluator> evaluator;
  server::Metrics metrics;
  std::unique_ptr<server::Endpoint> endpoint;
  std::unique_ptr<server::HttpServer> http;

  Rig() {
    dir = (std::filesystem::temp_directory_path() / ("rkg-http-fuzz-" + std::to_string(getpid())))
              .string();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    config.queryTimeoutMs = 200;  // a slow query is cut, not a timeout of the fuzzer
    config.maxResultRows = 1000;
    config.maxBodyBytes = 1 << 20;
    config.readTimeoutMs = 50;  // the input is all there is: a short body fails at once
    config.bodyTimeoutMs = 100;
    config.realtimePriority = 0;
    server::setLogLevel(server::LogLevel::Error);
    store = std::make_unique<storage::QuadStore>(dir + "/store.db");
    writer = std::make_unique<storage::WriterQueue>(*store);
    queries = server::makeEngineQueryService();
    evaluator = query::update::makeEngineEvaluator();
    endpoint = std::make_unique<server::Endpoint>(
        config, *store, *writer, *queries, evaluator.get(), std::vector<std::string>{}, metrics);
    http = std::make_unique<server::HttpServer>(config, *endpoint);
  }
  ~Rig() {
    http.reset();
    endpoint.reset();
    writer.reset();
    store.reset();
    std::filesystem::remove_all(dir);
  }
};

Rig& rig() {
  static Rig r;
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Rig& r = rig();
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0) std::abort();
  ::shutdown(fds[1], SHUT_WR);  // the client sends nothing beyond the input: reads see the end
  std::string answer;
  std::thread drain([&] {
    char buf[65536];
    for (ssize_t n; (n = ::recv(fds[1], buf, sizeof buf, 0)) > 0;)
      if (answer.size() < (1u << 16)) answer.append(buf, static_cast<std::size_t>(n));
  });
  const bool answered =
      r.http->serveBytes(fds[0], std::string(reinterpret_cast<const char*>(data), size));
  ::shutdown(fds[0], SHUT_RDWR);
  drain.join();
  ::close(fds[0]);
  ::close(fds[1]);
  if (answered && answer.rfind("HTTP/1.1 ", 0) != 0) {
    std::fprintf(stderr, "http_fuzz: an answer without a status line: %.200s\n", answer.c_str());
    std::abort();
  }
  // Writes accumulate; every thousandth input starts again from an empty store.
  static unsigned inputs = 0;
  if (++inputs % 1000 == 0)
    r.endpoint->sparql(server::HttpRequest{
        "POST", "/sparql", "", {{"content-type", "application/sparql-update"}}, "DROP ALL"});
  return 0;
}
