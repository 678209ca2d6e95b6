// SPDX-License-Identifier: MIT
// `rkgd`: the rkg server process. So far it opens the store and serves health and stats;
// the SPARQL Protocol, Graph Store Protocol and task routes are tracked in issues 4 and 5.
#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "storage/quad_store.h"

using namespace rkg::storage;

namespace {

constexpr const char* kUsage = R"(usage: rkgd [--db PATH] [--bind ADDR] [--port N] [--read-only]

Serves an rkg store over HTTP.
  --db PATH     SQLite store file (default: ./data/rkg.db; created if missing)
  --bind ADDR   address to listen on (default: 127.0.0.1)
  --port N      TCP port (default: 7878)
  --read-only   open the store read-only
Routes: GET /health, GET /stats.
)";

}  // namespace

int main(int argc, char** argv) {
  std::string db = "data/rkg.db", bind = "127.0.0.1";
  int port = 7878;
  StoreOptions so;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "rkgd: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--db") {
      db = value();
    } else if (a == "--bind") {
      bind = value();
    } else if (a == "--port") {
      port = std::stoi(value());
    } else if (a == "--read-only") {
      so.readOnly = true;
    } else {
      std::fprintf(stderr, "rkgd: unknown option %s\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  try {
    if (auto dir = std::filesystem::path(db).parent_path(); !dir.empty() && !so.readOnly)
      std::filesystem::create_directories(dir);
    // SIGTERM/SIGINT are taken by a thread with sigwait: a signal handler may not stop the
    // server safely. Blocked before any thread starts so that every thread inherits the mask.
    sigset_t stopSignals;
    sigemptyset(&stopSignals);
    sigaddset(&stopSignals, SIGTERM);
    sigaddset(&stopSignals, SIGINT);
    pthread_sigmask(SIG_BLOCK, &stopSignals, nullptr);
    QuadStore store(db, so);
    httplib::Server server;
    server.set_socket_options([](socket_t sock) {
      int one = 1;
      setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
      setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    });
    server.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
          std::string msg = "internal error";
          try {
            std::rethrow_exception(ep);
          } catch (const std::exception& e) {
            msg = e.what();
          } catch (...) {
          }
          res.status = 500;
          res.set_content(nlohmann::json{{"error", msg}}.dump(), "application/json");
        });
    server.Get("/health", [](const httplib::Request&, httplib::Response& res) {
      res.set_content(R"({"status":"ok"})", "application/json");
    });
    server.Get("/stats", [&](const httplib::Request&, httplib::Response& res) {
      StoreStats s = store.read().stats();
      res.set_content(nlohmann::json{{"quads", s.quads},
                                     {"terms", s.terms},
                                     {"namedGraphs", s.namedGraphs},
                                     {"fileBytes", s.fileBytes}}
                          .dump(),
                      "application/json");
    });
    if (!server.bind_to_port(bind, port)) {
      std::fprintf(stderr, "rkgd: cannot listen on %s:%d\n", bind.c_str(), port);
      return 1;
    }
    std::fprintf(stderr, "rkgd: serving %s on http://%s:%d\n", db.c_str(), bind.c_str(), port);
    std::thread stopper([&] {
      int sig = 0;
      sigwait(&stopSignals, &sig);
      std::fprintf(stderr, "rkgd: signal %d, stopping\n", sig);
      server.stop();
    });
    server.listen_after_bind();
    if (stopper.joinable()) {
      pthread_kill(stopper.native_handle(), SIGTERM);  // if listen ended for another reason
      stopper.join();
    }
    std::fprintf(stderr, "rkgd: stopped\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rkgd: %s\n", e.what());
    return 1;
  }
  return 0;
}
