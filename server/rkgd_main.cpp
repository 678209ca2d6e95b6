// SPDX-License-Identifier: MIT
// `rkgd`: reads the configuration, opens the store, starts the writer queue and the HTTP
// server, tells systemd it is ready, and on SIGTERM finishes the writes in flight and stops.
#include <pthread.h>
#include <systemd/sd-daemon.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "executor/conceptualizer.h"
#include "executor/executor.h"
#include "executor/task_service.h"
#include "server/config.h"
#include "server/endpoint.h"
#include "server/http_server.h"
#include "server/log.h"
#include "server/query_service.h"
#include "server/task_routes.h"
#include "server/update/engine_evaluator.h"
#include "server/writer_queue.h"
#include "storage/quad_store.h"

using namespace rkg::server;

namespace {

/// Pings the systemd watchdog while the store answers reads, if the unit asks for it.
class Watchdog {
 public:
  explicit Watchdog(rkg::storage::QuadStore& store) {
    std::uint64_t usec = 0;
    if (sd_watchdog_enabled(0, &usec) <= 0 || usec == 0) return;
    thread_ = std::thread([this, &store, period = std::chrono::microseconds(usec / 2)] {
      std::unique_lock lock(mu_);
      while (!cv_.wait_for(lock, period, [this] { return stop_; })) {
        try {
          (void)store.read().count(rkg::storage::QuadPattern{}, 1);
          sd_notify(0, "WATCHDOG=1");
        } catch (const std::exception& e) {
          log(LogLevel::Error, std::string("watchdog: store does not answer: ") + e.what());
        }
      }
    });
  }
  ~Watchdog() {
    {
      std::lock_guard lock(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace

int main(int argc, char** argv) {
  CommandLine cl;
  try {
    cl = parseCommandLine(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "rkgd: %s\n%s", e.what(), usage().c_str());
    return 2;
  }
  if (cl.help) {
    std::fputs(usage().c_str(), stdout);
    return 0;
  }
  const ServerConfig& config = cl.config;
  setLogLevel(logLevelFromName(config.logLevel));
  try {
    std::vector<std::string> tokens;
    if (!config.tokenFile.empty()) tokens = readTokenFile(config.tokenFile);
    if (auto dir = std::filesystem::path(config.db).parent_path(); !dir.empty() && !config.readOnly)
      std::filesystem::create_directories(dir);
    // SIGTERM/SIGINT are taken by a thread with sigwait: a signal handler may not stop the
    // server safely. Blocked before any thread starts so that every thread inherits the mask.
    sigset_t stopSignals;
    sigemptyset(&stopSignals);
    sigaddset(&stopSignals, SIGTERM);
    sigaddset(&stopSignals, SIGINT);
    pthread_sigmask(SIG_BLOCK, &stopSignals, nullptr);
    std::signal(SIGPIPE, SIG_IGN);

    rkg::storage::StoreOptions so;
    so.readOnly = config.readOnly;
    so.synchronousFull = config.synchronousFull;
    so.maxReaders = std::max(4, config.maxConcurrentQueries + 4);
    rkg::storage::QuadStore store(config.db, so);
    WriterQueue writer(store, config.groupCommitMaxBatch);
    Metrics metrics;
    auto queries = makeEngineQueryService();
    auto evaluator = update::makeEngineEvaluator();
    Endpoint endpoint(config, store, writer, *queries, evaluator.get(), tokens, metrics);
    HttpServer server(config, endpoint);
    // The executor ticks submitted tasks and writes their events into the same store.
    std::unique_ptr<rkg::executor::StoreEventWriter> events;
    std::unique_ptr<rkg::executor::Executor> executor;
    std::unique_ptr<rkg::executor::TaskService> tasks;
    std::unique_ptr<TaskRoutes> taskRoutes;
    if (!config.readOnly) {
      events = std::make_unique<rkg::executor::StoreEventWriter>(store);
      executor = std::make_unique<rkg::executor::Executor>(
          store, rkg::bt::NodeRegistry::withBuiltins(), *events);
      tasks = std::make_unique<rkg::executor::TaskService>(store, *executor);
      taskRoutes = std::make_unique<TaskRoutes>(*tasks, endpoint);
      server.mountTasks(*taskRoutes);
      executor->start();
    }
    if (!server.bind()) {
      log(LogLevel::Error, "cannot listen on " + config.bind + ":" + std::to_string(config.port));
      return 1;
    }
    log(LogLevel::Info, "serving " + config.db + " on http://" + config.bind + ":" +
                            std::to_string(server.port()) +
                            (tokens.empty() ? "" : " (writes need a token)") +
                            (config.readOnly ? " (read-only)" : ""));
    std::thread stopper([&] {
      int sig = 0;
      sigwait(&stopSignals, &sig);
      log(LogLevel::Info, "signal " + std::to_string(sig) + ", stopping");
      sd_notify(0, "STOPPING=1");
      server.stop();
    });
    {
      Watchdog watchdog(store);
      sd_notify(0, "READY=1");
      server.listen();
    }
    if (stopper.joinable()) {
      pthread_kill(stopper.native_handle(), SIGTERM);  // if listen ended for another reason
      stopper.join();
    }
    if (executor) executor->stop();  // halts a running task and flushes its events
    writer.stop();                   // commits the writes in flight before the store closes
    log(LogLevel::Info, "stopped");
  } catch (const std::exception& e) {
    log(LogLevel::Error, e.what());
    return 1;
  }
  return 0;
}
