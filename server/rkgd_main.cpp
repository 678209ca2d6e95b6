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
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#if RKG_WITH_EXECUTOR
#include "executor/bt/clock.h"
#include "executor/conceptualizer.h"
#include "executor/executor.h"
#include "executor/ontology.h"
#include "executor/robot/robot_actions.h"
#include "executor/robot/robot_session.h"
#include "executor/specify/hook.h"
#include "executor/specify/specifier.h"
#include "executor/task_service.h"
#endif
#include "query/update/engine_evaluator.h"
#include "server/admin_routes.h"
#include "server/config.h"
#include "server/endpoint.h"
#include "server/http_server.h"
#include "server/log.h"
#include "server/query_service.h"
#include "server/upstream/replication.h"
#if RKG_WITH_EXECUTOR
#include "server/robot_routes.h"
#include "server/task_routes.h"
#endif
#include "storage/quad_store.h"
#include "storage/writer_queue.h"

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
#if RKG_WITH_EXECUTOR
  // Empty directories mean the built-in defaults.
  const std::string kbDir = config.kbDir.empty() ? std::string(RKG_SPECIFY_KB_DIR) : config.kbDir;
  const std::string ontologyDir =
      config.ontologyDir.empty() ? std::string(RKG_ONTOLOGY_DIR) : config.ontologyDir;
#endif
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

    rkg::storage::keepHeapMemory();  // before the threads start: see writer_queue.h
    rkg::storage::StoreOptions so;
    so.readOnly = config.readOnly;
    so.synchronousFull = config.synchronousFull;
    so.maxReaders = std::max(4, config.maxConcurrentQueries + 4);
    so.pageSize = config.pageSize;
    rkg::storage::WriterQueue::Options wo;
    wo.maxBatch = config.groupCommitMaxBatch;
    wo.logCapBytes = static_cast<std::uint64_t>(config.walCapMiB) << 20;
    wo.realtimePriority = config.realtimePriority;
    wo.gather = std::chrono::microseconds(config.groupCommitGatherMicros);
    rkg::storage::WriterQueue::configureStore(wo, so);
    rkg::storage::QuadStore store(config.db, so);
    rkg::storage::WriterQueue writer(store, wo);
    if (config.realtimePriority > 0 && !writer.realtime())
      log(LogLevel::Warn, "realtime-priority " + std::to_string(config.realtimePriority) +
                              ": not permitted (needs CAP_SYS_NICE or RLIMIT_RTPRIO), the "
                              "writer and executor threads run in the normal class");
    Metrics metrics;
    auto queries = makeEngineQueryService(config.maxQueryDepth);
    auto evaluator = rkg::query::update::makeEngineEvaluator();
    Endpoint endpoint(config, store, writer, *queries, evaluator.get(), tokens, metrics);
    HttpServer server(config, endpoint);
    server.addMetrics(metrics);
    // Backups and the retention policy's pruning of raw tick history (issue 17).
    AdminRoutes admin(config, store, writer, endpoint);
    server.mountAdmin(admin);
    if (!config.readOnly) admin.startPeriodicPruning();
    // Replication (issue 16): the outbox observes every commit from here on.
    auto replication = upstream::startReplication(config, store, writer, metrics);
    if (replication)
      endpoint.addHealthPart("upstream",
                             [r = replication.get()] { return r->shipper().healthJson(); });
#if RKG_WITH_EXECUTOR
    // The executor ticks submitted tasks and writes their events into the same store.
    std::unique_ptr<rkg::executor::StoreEventWriter> events;
    std::unique_ptr<rkg::executor::robot::RobotSession> robot;
    rkg::executor::bt::VirtualClock simClock;
    std::shared_ptr<rkg::executor::specify::Specifier> specifier;
    std::unique_ptr<rkg::executor::Executor> executor;
    std::unique_ptr<rkg::executor::TaskService> tasks;
    std::unique_ptr<TaskRoutes> taskRoutes;
    std::unique_ptr<RobotRoutes> robotRoutes;
#endif
    // The store's hot-range cache (storage/README.md): what it holds and how often it turns over.
    metrics.addGauge("rkg_hot_cache_bytes", "Memory held by the hot-range cache's arrays.",
                     [&store] { return static_cast<double>(store.hotCacheStats().bytes); });
    metrics.addGauge("rkg_hot_cache_arrays", "Arrays (one predicate in one order) held.",
                     [&store] { return static_cast<double>(store.hotCacheStats().runs); });
    metrics.addCounter("rkg_hot_cache_builds_total", "Arrays built.",
                       [&store] { return static_cast<double>(store.hotCacheStats().builds); });
    metrics.addCounter("rkg_hot_cache_resets_total",
                       "Times a newer data version dropped the arrays.",
                       [&store] { return static_cast<double>(store.hotCacheStats().resets); });
    metrics.addCounter("rkg_hot_cache_refused_total", "Builds refused by the memory cap.",
                       [&store] { return static_cast<double>(store.hotCacheStats().refused); });
#if RKG_WITH_EXECUTOR
    if (!config.readOnly) {
      if (!config.noOntology) {
        // The schema in its own named graph (issue 5): unchanged files write nothing.
        const auto onto = rkg::executor::loadOntology(store, {.directory = ontologyDir});
        log(LogLevel::Info,
            onto.graph + (onto.written ? ": loaded " + std::to_string(onto.triples) +
                                             " triples from " + ontologyDir
                                       : ": unchanged"));
      }
      // Tick events and the executor's task-state writes share the one writer queue (and
      // its group commits) with updates and Graph Store writes.
      events = std::make_unique<rkg::executor::StoreEventWriter>(writer);
      rkg::executor::bt::NodeRegistry registry = rkg::executor::bt::NodeRegistry::withBuiltins();
      registry.setLimits({.maxDepth = config.maxTreeDepth, .maxNodes = config.maxTreeNodes});
      rkg::executor::ExecutorOptions eo;
      eo.writerQueue = &writer;
      eo.realtimePriority = writer.realtime() ? config.realtimePriority : 0;
      if (!config.noRobot) {
        // The simulated Gen3 behind the robot action nodes, on the virtual clock.
        rkg::executor::robot::SessionOptions so;
        so.scenesDir = config.scenesDir;
        so.defaultScene = config.scene;
        so.driver = config.robot == "kortex" ? "kortex" : config.sim;
        so.robotAddress = config.robotAddress;
        so.publish = true;  // GET /robot and the console read its state
        if (!so.driver.empty() && !rkg::drivers::driverAvailable(so.driver))
          throw std::runtime_error("robot driver " + so.driver + " is not available (drivers: " +
                                   rkg::drivers::driverHelp() + ")");
        robot = std::make_unique<rkg::executor::robot::RobotSession>(so);
        rkg::executor::robot::registerRobotActions(registry, *robot);
        eo.virtualClock = &simClock;
        eo.pace = config.simSpeed;
      }
      executor = std::make_unique<rkg::executor::Executor>(store, std::move(registry), *events, eo);
      if (robot) executor->setEnvironment(robot.get());
      metrics.addGauge("rkg_executor_running", "1 while the executor runs a task.",
                       [ex = executor.get()] { return ex->current() ? 1.0 : 0.0; });
      metrics.addGauge("rkg_executor_task_ticks", "Root ticks of the task being run (0: none).",
                       [ex = executor.get()] {
                         const auto live = ex->current();
                         return live ? static_cast<double>(live->ticks) : 0.0;
                       });
      // Since start-up: how long tick events took to become visible (tick -> commit).
      for (const char* q : {"0.5", "0.99", "1"})
        metrics.addGauge(
            "rkg_executor_tick_to_commit_seconds",
            "Tick-to-commit latency of tick events since start-up, by quantile (within 3%).",
            [ev = events.get(), q = std::stod(q)] { return ev->stats().latencyQuantile(q) / 1e6; },
            std::string("quantile=\"") + q + "\"");
      metrics.addCounter("rkg_executor_tick_batches_total", "Tick event batches committed.",
                         [ev = events.get()] { return static_cast<double>(ev->stats().batches); });
      tasks = std::make_unique<rkg::executor::TaskService>(store, *executor);
      if (!config.noKb) {
        // Algorithm 1's first stage: a task with only a context gets the tree of the most
        // relevant successful experience, at submission (the reply explains it) or, for task
        // graphs written by other means, when the executor pulls it.
        // The knowledge base is loaded when a task first needs it, if its graphs are absent
        // (a fresh store stays empty until then; --load-kb loads it at start-up).
        auto kbReady = std::make_shared<std::once_flag>();
        auto ensureKb = [&store, kbDir, kbReady] {
          std::call_once(*kbReady, [&] {
            const std::size_t loaded = rkg::executor::specify::ensureKnowledgeBase(store, kbDir);
            if (loaded > 0)
              log(LogLevel::Info,
                  "knowledge base: loaded " + std::to_string(loaded) + " quads from " + kbDir);
          });
        };
        if (config.loadKb) ensureKb();
        rkg::executor::specify::SpecifierConfig sc;
        sc.scenesDir =
            config.scenesDir.empty() ? std::string(RKG_SPECIFY_SCENES_DIR) : config.scenesDir;
        specifier = std::make_shared<rkg::executor::specify::Specifier>(sc);
        rkg::executor::specify::HookOptions ho;
        ho.method = *rkg::executor::specify::parseMethod(config.specifyMethod);
        ho.firstFrame = [specifier](const rkg::executor::task::TaskDescription& t) {
          return t.scene.empty() ? cv::Mat() : specifier->renderFrame(t.scene, t.sceneSeed);
        };
        rkg::executor::specify::HookOptions executorHook = ho;
        executorHook.onSpecified = rkg::executor::specify::explanationWriter(store);
        auto hook = rkg::executor::specify::makeSpecifyHook(specifier, executorHook);
        executor->setSpecifier([hook, ensureKb, &store](rkg::executor::task::TaskDescription& t,
                                                        const rkg::storage::Snapshot&) {
          if (t.tree || t.contextLabel.empty()) return;
          ensureKb();
          hook(t, store.read());  // a snapshot that sees the knowledge base just loaded
        });
        tasks->setSpecifier(
            [specifier, ho, ensureKb, &store, robotSession = robot.get()](
                rkg::executor::task::TaskDescription& t, const rkg::storage::Snapshot&) {
              ensureKb();
              rkg::executor::specify::SubmitResult r =
                  rkg::executor::specify::specifyOnSubmit(*specifier, t, store.read(), ho);
              // The task graph records the world it will run in.
              if (r.found && t.scene.empty() && robotSession != nullptr)
                t.scene = std::filesystem::path(robotSession->chooseScene(t)).filename().string();
              return rkg::executor::SubmitSpecification{r.found, std::move(r.reason),
                                                        std::move(r.json), std::move(r.triples)};
            });
      }
      taskRoutes = std::make_unique<TaskRoutes>(*tasks, endpoint);
      server.mountTasks(*taskRoutes);
      if (robot) {
        robotRoutes = makeRobotRoutes(*robot, endpoint, config.robotTestHooks);
        server.mountRobot(*robotRoutes);
      }
      executor->start();
    }
#else
    log(LogLevel::Info,
        "this rkgd is built without the executor (RKG_ONLY): no /tasks, no robot, "
        "no schema graph");
#endif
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
#if RKG_WITH_EXECUTOR
    if (executor) executor->stop();  // halts a running task and flushes its events
#endif
    if (replication) replication->stop();  // before the writer: it removes sent rows through it
    writer.stop();                         // commits the writes in flight before the store closes
    log(LogLevel::Info, "stopped");
  } catch (const std::exception& e) {
    log(LogLevel::Error, e.what());
    return 1;
  }
  return 0;
}
