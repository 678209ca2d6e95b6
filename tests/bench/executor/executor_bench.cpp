// SPDX-License-Identifier: MIT
// Issue 5's executor benchmark: a 50-node tree ticked at 1 kHz with conceptualization on,
// while SPARQL clients query the live history; reports ticks/s, commits/s, quads/s, tick
// latency and tick-to-commit latency (a measurement: nothing here asserts a time).
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "executor/bt/registry.h"
#include "executor/conceptualizer.h"
#include "executor/executor.h"
#include "executor/ontology.h"
#include "executor/task_service.h"
#include "query/engine.h"
#include "storage/quad_store.h"
#include "storage/writer_queue.h"

namespace {

using namespace rkg;
using Clock = std::chrono::steady_clock;

struct Config {
  double seconds = 60;
  double rate = 1000;
  int nodes = 50;
  std::string shape = "sequence";  // sequence | all
  int readers = 4;
  int readerPauseMs = 10;
  int readerNice = 19;       // rkgd runs its query threads at nice 19 and SCHED_IDLE
  bool readerIdle = true;    // (server/detail/query_pool.h)
  int walCapMiB = 1024;      // rkgd's default log gate (storage/writer_queue.h)
  int gatherMicros = 0;      // WriterQueue::Options::gather
  int checkpointKiB = -1;    // -1: the store's default background checkpoint threshold
  int pageSize = 0;          // 0: the store's default page size
  int realtimePriority = 5;  // rkgd's default realtime-priority (writer and executor threads)
  bool fullScans = false;
  bool explain = false;
  bool paced = true;           // real time at `rate`; false: a virtual clock, as fast as possible
  std::string mode = "group";  // group | tick (StoreEventWriter::Mode)
  std::string db;              // empty: a temporary file
  std::string ontology;        // empty: the source tree's ontology/
};

void usage() {
  std::printf(
      "rkg_executor_bench [options]\n"
      "  --seconds S        task length in tree time (default 60; ticks = S * rate)\n"
      "  --rate HZ          tick rate (default 1000)\n"
      "  --nodes N          tree size (default 50)\n"
      "  --shape sequence|all  sequence: Repeat > Sequence of leaves that each run 20 ticks\n"
      "                     (3 nodes ticked per tick); all: Parallel over leaves that keep\n"
      "                     running (every node ticked every tick). Default sequence\n"
      "  --readers K        SPARQL clients (default 4), each: query, pause, repeat\n"
      "  --reader-pause-ms M  pause between a client's queries (default 10)\n"
      "  --reader-nice N    the clients' niceness (default 19, as rkgd's query threads)\n"
      "  --reader-normal    clients at SCHED_OTHER (default SCHED_IDLE, as rkgd's query threads)\n"
      "  --wal-cap-mib N    the writer queue's log gate, as rkgd's wal-cap-mib (default 1024; 0:\n"
      "                     off, the store's own restarting checkpoints instead)\n"
      "  --realtime-priority N  SCHED_FIFO priority of the writer and the ticking thread, as\n"
      "                     rkgd's realtime-priority (default 5; 0: the normal class)\n"
      "  --gather-us N      the writer waits this long for more writes before a commit (0)\n"
      "  --checkpoint-kib N the store's background checkpoint threshold, KiB of log\n"
      "                     (default: StoreOptions' own)\n"
      "  --page-size N      the store file's page size, bytes (default: StoreOptions' own)\n"
      "  --full-scans       clients also run whole-history queries (COUNT, latest per node)\n"
      "  --explain          print each client query's plan on the final history\n"
      "  --unpaced          virtual clock: tick as fast as possible (throughput)\n"
      "  --mode group|tick  StoreEventWriter group commit (default) or a commit per tick\n"
      "  --db PATH          store file (default: a fresh temporary file, removed after)\n"
      "  --ontology DIR     ontology folder loaded first (default: %s/ontology)\n",
      RKG_SOURCE_DIR);
}

Config parse(int argc, char** argv) {
  Config c;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--seconds") {
      c.seconds = std::stod(value());
    } else if (a == "--rate") {
      c.rate = std::stod(value());
    } else if (a == "--nodes") {
      c.nodes = std::stoi(value());
    } else if (a == "--shape") {
      c.shape = value();
    } else if (a == "--readers") {
      c.readers = std::stoi(value());
    } else if (a == "--reader-pause-ms") {
      c.readerPauseMs = std::stoi(value());
    } else if (a == "--reader-nice") {
      c.readerNice = std::stoi(value());
    } else if (a == "--reader-normal") {
      c.readerIdle = false;
    } else if (a == "--wal-cap-mib") {
      c.walCapMiB = std::stoi(value());
    } else if (a == "--realtime-priority") {
      c.realtimePriority = std::stoi(value());
    } else if (a == "--gather-us") {
      c.gatherMicros = std::stoi(value());
    } else if (a == "--checkpoint-kib") {
      c.checkpointKiB = std::stoi(value());
    } else if (a == "--page-size") {
      c.pageSize = std::stoi(value());
    } else if (a == "--full-scans") {
      c.fullScans = true;
    } else if (a == "--explain") {
      c.explain = true;
    } else if (a == "--unpaced") {
      c.paced = false;
    } else if (a == "--mode") {
      c.mode = value();
    } else if (a == "--db") {
      c.db = value();
    } else if (a == "--ontology") {
      c.ontology = value();
    } else if (a == "--help" || a == "-h") {
      usage();
      std::exit(0);
    } else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      usage();
      std::exit(2);
    }
  }
  if ((c.shape != "sequence" && c.shape != "all") || c.nodes < 3 ||
      (c.mode != "group" && c.mode != "tick")) {
    usage();
    std::exit(2);
  }
  return c;
}

/// A simulated action: Running for `running` ticks of each run, then Success.
class SimAction final : public executor::bt::StatefulAction {
 public:
  explicit SimAction(std::int64_t running) : running_(running) {}
  executor::bt::Status onStart(executor::bt::TickContext&) override {
    left_ = running_;
    return step();
  }
  executor::bt::Status onRunning(executor::bt::TickContext&) override { return step(); }
  void onHalted(executor::bt::TickContext&) override {}

 private:
  executor::bt::Status step() {
    return left_-- > 0 ? executor::bt::Status::Running : executor::bt::Status::Success;
  }
  std::int64_t running_, left_ = 0;
};

executor::bt::NodeRegistry registry() {
  executor::bt::NodeRegistry r = executor::bt::NodeRegistry::withBuiltins();
  r.addStatefulAction(
      "Sim",
      [](const executor::bt::NodeSpec& spec) {
        return std::make_unique<SimAction>(spec.params.getInt("running", 0));
      },
      std::vector<std::string>{"running"});
  return r;
}

std::string leaves(int n, long running) {
  std::string out;
  for (int i = 0; i < n; ++i)
    out += std::string(i ? "," : "") + R"({"type": "Sim", "name": "n)" + std::to_string(i) +
           R"(", "params": {"running": )" + std::to_string(running) + "}}";
  return out;
}

std::string taskJson(const Config& c) {
  std::string tree;
  if (c.shape == "sequence") {
    tree = R"({"type": "Repeat", "name": "loop", "params": {"numCycles": -1}, "children": [
             {"type": "Sequence", "name": "root", "children": [)" +
           leaves(c.nodes - 2, 20) + "]}]}";
  } else {
    tree = R"({"type": "Parallel", "name": "root", "children": [)" +
           leaves(c.nodes - 1, 1000000000) + "]}";
  }
  return R"({"id": "bench", "actor": "robot_1", "place": "table", "tickRate": )" +
         std::to_string(c.rate) + R"(, "tree": )" + tree + "}";
}

double quantile(std::vector<std::uint32_t> v, double q) {
  if (v.empty()) return 0;
  auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  k = std::clamp<std::size_t>(k, 1, v.size()) - 1;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return a + " " + b + " " + c;
}

/// The SPARQL clients' queries over the live history. `%NOW%` becomes the dateTime one
/// second before the current tick's wall time.
std::vector<std::string> readerQueries(bool fullScans) {
  const std::string p =
      "PREFIX sem: <http://semanticweb.cs.vu.nl/2009/11/sem/>\n"
      "PREFIX kgs: <https://w3id.org/rkg/kgs#>\n"
      "PREFIX revt: <https://w3id.org/rkg/revt#>\n"
      "PREFIX xsd: <http://www.w3.org/2001/XMLSchema#>\n";
  const std::string g = "GRAPH <https://w3id.org/rkg/graph/history/bench> ";
  std::vector<std::string> q = {
      // The events of the last second, with their statuses (a dashboard's live view).
      p + "SELECT ?e ?s WHERE { " + g +
          "{ ?e sem:hasTimeStamp ?t ; kgs:hasStatus ?s FILTER(?t >= %NOW%) } }",
      // The latest ten ticks of one node.
      p + "SELECT ?e ?i ?s WHERE { " + g +
          "{ revt:bench_root sem:hasSubEvent ?e . ?e kgs:tickIndex ?i ; kgs:hasStatus ?s } } "
          "ORDER BY DESC(?i) LIMIT 10",
      // The latest status of every node ticked in the last second.
      p + "SELECT ?node (MAX(?i) AS ?last) WHERE { " + g +
          "{ ?node sem:hasSubEvent ?e . ?e sem:hasTimeStamp ?t ; kgs:tickIndex ?i "
          "FILTER(?t >= %NOW%) } } GROUP BY ?node",
      // How routing went in the last second: the nextEvent links.
      p + "SELECT (COUNT(*) AS ?n) WHERE { " + g +
          "{ ?a kgs:nextEvent ?b . ?a sem:hasTimeStamp ?t FILTER(?t >= %NOW%) } }",
  };
  if (fullScans) {
    q.push_back(p + "SELECT (COUNT(*) AS ?n) WHERE { " + g + "{ ?e kgs:hasStatus ?s } }");
    q.push_back(p + "SELECT ?node (MAX(?i) AS ?last) WHERE { " + g +
                "{ ?node sem:hasSubEvent ?e . ?e kgs:tickIndex ?i } } GROUP BY ?node");
  }
  return q;
}

std::string dateTimeLiteral(std::int64_t millis) {
  return "\"" + executor::dateTimeLexical(millis) + "\"^^xsd:dateTime";
}

class CountingSink final : public query::ResultSink {
 public:
  void begin(std::span<const std::string>) override {}
  void row(std::span<const std::optional<storage::TermView>>) override { ++rows; }
  void end() override {}
  void boolean(bool) override {}
  void triple(const storage::TermView&, const storage::TermView&,
              const storage::TermView&) override {}
  std::uint64_t rows = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const Config config = parse(argc, argv);
  namespace fs = std::filesystem;
  const bool temporary = config.db.empty();
  const std::string path = temporary
                               ? (fs::temp_directory_path() /
                                  ("rkg_executor_bench_" + std::to_string(::getpid()) + ".db"))
                                     .string()
                               : config.db;
  if (temporary) fs::remove(path);
  int rc = 0;
  {
    // The store, writer queue and log gate as rkgd sets them up (server/rkgd_main.cpp).
    storage::keepHeapMemory();
    storage::StoreOptions so;
    storage::WriterQueue::Options wo;
    wo.logCapBytes = static_cast<std::uint64_t>(config.walCapMiB) << 20;
    wo.maxBatch = 256;
    wo.realtimePriority = config.realtimePriority;
    wo.gather = std::chrono::microseconds(config.gatherMicros);
    storage::WriterQueue::configureStore(wo, so);
    if (config.checkpointKiB >= 0)
      so.backgroundCheckpointBytes = static_cast<std::uint64_t>(config.checkpointKiB) << 10;
    if (config.pageSize > 0) so.pageSize = config.pageSize;
    storage::QuadStore store(path, so);
    storage::WriterQueue queue(store, wo);
    executor::OntologyOptions onto;
    onto.directory =
        config.ontology.empty() ? std::string(RKG_SOURCE_DIR) + "/ontology" : config.ontology;
    executor::loadOntology(store, onto);

    executor::StoreEventWriter writer(queue, config.mode == "group"
                                                 ? executor::StoreEventWriter::Mode::GroupCommit
                                                 : executor::StoreEventWriter::Mode::PerTick);
    executor::bt::VirtualClock virtualClock;
    executor::ExecutorOptions options;
    options.writerQueue = &queue;
    if (!config.paced) options.virtualClock = &virtualClock;
    const std::int64_t wallStart = std::chrono::duration_cast<std::chrono::milliseconds>(
                                       std::chrono::system_clock::now().time_since_epoch())
                                       .count();
    options.wallMillis = [wallStart] { return wallStart; };
    const auto ticks = static_cast<std::uint64_t>(std::llround(config.seconds * config.rate));
    options.maxTicksPerTask = ticks;
    std::vector<std::uint32_t> tickNanos;
    tickNanos.reserve(ticks + 1);
    std::atomic<std::int64_t> treeMillis{0};    // tree time of the latest tick, for %NOW%
    std::vector<Clock::time_point> tickStarts;  // for lateness against the first tick's schedule
    tickStarts.reserve(ticks + 1);
    options.tickTimer = [&](std::chrono::nanoseconds d) {
      tickStarts.push_back(Clock::now() - d);
      tickNanos.push_back(
          static_cast<std::uint32_t>(std::min<std::int64_t>(d.count(), UINT32_MAX)));
      treeMillis = std::llround(static_cast<double>(tickNanos.size()) * 1000.0 / config.rate);
    };
    executor::Executor exec(store, registry(), writer, options);
    executor::TaskService service(store, exec);
    service.submitJson(taskJson(config));

    // The clients: each runs the queries in turn on a fresh snapshot, then pauses.
    const std::vector<std::string> queries = readerQueries(config.fullScans);
    query::QueryEngine engine;
    std::atomic<bool> done{false};
    std::mutex latencyMutex;
    std::vector<std::uint32_t> queryMicros;
    std::atomic<std::uint64_t> rows{0}, failures{0};
    std::vector<std::thread> clients;
    for (int r = 0; r < config.readers; ++r) {
      clients.emplace_back([&, r] {
        setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), config.readerNice);
        if (config.readerIdle) {
          sched_param none{};
          pthread_setschedparam(pthread_self(), SCHED_IDLE, &none);
        }
        std::vector<std::uint32_t> mine;
        for (std::size_t k = static_cast<std::size_t>(r); !done; ++k) {
          std::string text = queries[k % queries.size()];
          const std::string now = dateTimeLiteral(wallStart + treeMillis.load() - 1000);
          for (std::size_t at; (at = text.find("%NOW%")) != std::string::npos;)
            text.replace(at, 5, now);
          const auto t0 = Clock::now();
          try {
            CountingSink sink;
            auto snap = queue.read();  // as rkgd's queries: through the log gate
            engine.execute(*snap, text, {}, sink);
            rows += sink.rows;
          } catch (const std::exception& e) {
            if (failures++ == 0) std::fprintf(stderr, "query failed: %s\n", e.what());
          }
          mine.push_back(static_cast<std::uint32_t>(
              std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0).count()));
          std::this_thread::sleep_for(std::chrono::milliseconds(config.readerPauseMs));
        }
        std::lock_guard lock(latencyMutex);
        queryMicros.insert(queryMicros.end(), mine.begin(), mine.end());
      });
    }

    // The executor thread's class in rkgd (Executor::start), here for the thread that ticks.
    const bool realtime = config.realtimePriority > 0 && config.paced &&
                          storage::setRealtimePriority(pthread_self(), config.realtimePriority);
    if (config.realtimePriority > 0 && (!queue.realtime() || (config.paced && !realtime)))
      std::fprintf(stderr, "realtime-priority %d: not permitted, normal class\n",
                   config.realtimePriority);
    const double cpu0 = cpuSeconds();
    const auto t0 = Clock::now();
    exec.runNext();  // ticks until maxTicksPerTask, then flushes the writer
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    const double cpu = cpuSeconds() - cpu0;
    done = true;
    for (auto& c : clients) c.join();

    const executor::WriterStats s = writer.stats();
    const double ticksPerSecond = static_cast<double>(s.batches) / elapsed;
    std::printf(
        "executor bench: %d-node tree (%s), %s at %.0f Hz, %s commit, %d readers (pause %d ms, "
        "nice %d%s%s), writer %s\n"
        "  ticks %llu in %.2f s: %.0f ticks/s, %.0f commits/s (%.1f ticks/commit), %.0f quads/s "
        "(%.1f quads/tick)\n"
        "  tick (with conceptualization) p50 %.1f us, p99 %.1f us, max %.1f us\n"
        "  tick-to-commit p50 %.2f ms, p99 %.2f ms, max %.2f ms\n"
        "  commit (transaction open to committed) p50 %.2f ms, p99 %.2f ms (waiting to open: p99 "
        "%.2f ms, max %.2f ms)\n  writer CPU %.3f s: "
        "begin %.3f, encode %.3f, insert %.3f (%.2f us/quad), COMMIT %.3f (%.3f ms/commit)\n"
        "  readers: %zu queries (%.0f/s), %llu rows, %llu failures, latency p50 %.2f ms, p99 %.2f "
        "ms\n"
        "  process CPU %.2f s (%.0f%% of one core); load average %s\n",
        config.nodes, config.shape.c_str(), config.paced ? "real time" : "virtual time (unpaced)",
        config.rate, config.mode == "group" ? "group" : "per-tick", config.readers,
        config.readerPauseMs, config.readerNice, config.readerIdle ? ", SCHED_IDLE" : "",
        config.fullScans ? ", full scans" : "",
        queue.realtime() ? ("SCHED_FIFO " + std::to_string(config.realtimePriority)).c_str()
                         : "normal class",
        static_cast<unsigned long long>(s.batches), elapsed, ticksPerSecond,
        static_cast<double>(s.commits) / elapsed,
        s.commits ? static_cast<double>(s.batches) / static_cast<double>(s.commits) : 0.0,
        static_cast<double>(s.quads) / elapsed,
        s.batches ? static_cast<double>(s.quads) / static_cast<double>(s.batches) : 0.0,
        quantile(tickNanos, 0.5) / 1000, quantile(tickNanos, 0.99) / 1000,
        quantile(tickNanos, 1.0) / 1000, s.latencyQuantile(0.5) / 1000,
        s.latencyQuantile(0.99) / 1000, s.latencyQuantile(1.0) / 1000, s.commitQuantile(0.5) / 1000,
        s.commitQuantile(0.99) / 1000, s.openQuantile(0.99) / 1000, s.openQuantile(1.0) / 1000,
        s.cpuBegin + s.cpuEncode + s.cpuInsert + s.cpuCommit, s.cpuBegin, s.cpuEncode, s.cpuInsert,
        s.quads ? 1e6 * s.cpuInsert / static_cast<double>(s.quads) : 0.0, s.cpuCommit,
        s.commits ? 1e3 * s.cpuCommit / static_cast<double>(s.commits) : 0.0, queryMicros.size(),
        static_cast<double>(queryMicros.size()) / elapsed,
        static_cast<unsigned long long>(rows.load()),
        static_cast<unsigned long long>(failures.load()), quantile(queryMicros, 0.5) / 1000,
        quantile(queryMicros, 0.99) / 1000, cpu, 100 * cpu / elapsed, loadAverage().c_str());
    std::printf(
        "{\"ticks\": %llu, \"seconds\": %.3f, \"ticks_per_s\": %.1f, \"commits_per_s\": %.1f, "
        "\"quads_per_s\": %.1f, \"tick_p50_us\": %.1f, \"tick_p99_us\": %.1f, "
        "\"commit_latency_p50_ms\": %.3f, \"commit_latency_p99_ms\": %.3f, "
        "\"commit_latency_max_ms\": %.3f, \"queries\": %zu, \"query_p99_ms\": %.3f, "
        "\"writer_cpu_s\": %.3f, \"cpu_s\": %.2f}\n",
        static_cast<unsigned long long>(s.batches), elapsed, ticksPerSecond,
        static_cast<double>(s.commits) / elapsed, static_cast<double>(s.quads) / elapsed,
        quantile(tickNanos, 0.5) / 1000, quantile(tickNanos, 0.99) / 1000,
        s.latencyQuantile(0.5) / 1000, s.latencyQuantile(0.99) / 1000,
        s.latencyQuantile(1.0) / 1000, queryMicros.size(), quantile(queryMicros, 0.99) / 1000,
        s.cpuBegin + s.cpuEncode + s.cpuInsert + s.cpuCommit, cpu);
    if (config.paced && tickStarts.size() > 1) {
      // How late each tick started against the schedule of the first (due every 1/rate s).
      std::vector<std::uint32_t> lateMicros;
      lateMicros.reserve(tickStarts.size());
      for (std::size_t n = 0; n < tickStarts.size(); ++n) {
        const auto due = tickStarts[0] + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(n / config.rate));
        const auto late =
            std::chrono::duration_cast<std::chrono::microseconds>(tickStarts[n] - due).count();
        lateMicros.push_back(static_cast<std::uint32_t>(std::clamp<std::int64_t>(late, 0, 1e9)));
      }
      // When the worst stalls began (a stall makes the ticks after it late too).
      std::string stalls;
      for (std::size_t n = 1; n < lateMicros.size(); ++n)
        if (lateMicros[n] > 20000 && lateMicros[n - 1] < lateMicros[n] - 10000 &&
            stalls.size() < 200)
          stalls += " " + std::to_string(n / config.rate).substr(0, 5) +
                    "s:" + std::to_string(lateMicros[n] / 1000) + "ms";
      std::printf(
          "  tick start lateness p50 %.3f ms, p99 %.3f ms, max %.2f ms; stalls >20 ms at%s\n",
          quantile(lateMicros, 0.5) / 1000, quantile(lateMicros, 0.99) / 1000,
          quantile(lateMicros, 1.0) / 1000, stalls.empty() ? " none" : stalls.c_str());
    }
    const storage::WriterQueue::GateStats gate = queue.gateStats();
    const storage::CheckpointStats log = store.checkpointStats();
    std::printf(
        "  log gate (cap %d MiB): %llu closes, %llu restarts, %llu timeouts, readers held %.2f s, "
        "writer held at most %.1f ms, %llu tries given up; log %.1f MiB at the end (pages of %llu "
        "bytes)\n",
        config.walCapMiB, static_cast<unsigned long long>(gate.closes),
        static_cast<unsigned long long>(gate.restarts),
        static_cast<unsigned long long>(gate.timeouts), gate.pausedSeconds,
        1e3 * gate.longestHoldSeconds, static_cast<unsigned long long>(gate.longTails),
        static_cast<double>(log.lastLogBytes()) / (1 << 20),
        static_cast<unsigned long long>(log.pageSize));
    // What each client query costs on the final history (alone, best of three).
    for (std::size_t k = 0; k < queries.size(); ++k) {
      std::string text = queries[k];
      const std::string now = dateTimeLiteral(wallStart + treeMillis.load() - 1000);
      for (std::size_t at; (at = text.find("%NOW%")) != std::string::npos;)
        text.replace(at, 5, now);
      double best = 1e30;
      std::uint64_t answer = 0;
      for (int run = 0; run < 3; ++run) {
        CountingSink sink;
        const auto q0 = Clock::now();
        auto snap = store.read();
        engine.execute(snap, text, {}, sink);
        best = std::min(best, std::chrono::duration<double, std::milli>(Clock::now() - q0).count());
        answer = sink.rows;
      }
      std::printf("  query %zu on the final history: %.2f ms, %llu rows\n", k + 1, best,
                  static_cast<unsigned long long>(answer));
      if (config.explain) std::printf("%s\n", engine.explain(store.read(), text, {}).c_str());
    }
    // Every tick, plus the halt events of the nodes running when maxTicksPerTask ends it.
    if (s.batches < ticks) {
      std::fprintf(stderr, "expected %llu ticks, the writer committed %llu\n",
                   static_cast<unsigned long long>(ticks),
                   static_cast<unsigned long long>(s.batches));
      rc = 1;
    }
  }
  if (temporary)
    for (const char* ext : {"", "-wal", "-shm"}) fs::remove(path + ext);
  return rc;
}
