// SPDX-License-Identifier: MIT
// Parsing rkgd's config file and command line into a ServerConfig.
#include "server/config.h"

#include "server/lifecycle.h"
#include "storage/quad_store.h"

#include <charconv>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <sstream>

namespace rkg::server {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

bool parseBool(std::string_view key, std::string_view v) {
  if (v == "true" || v == "yes" || v == "on" || v == "1") return true;
  if (v == "false" || v == "no" || v == "off" || v == "0") return false;
  throw ConfigError(std::string(key) + ": expected true or false, got '" + std::string(v) + "'");
}

template <class T>
T parseNumber(std::string_view key, std::string_view v, T min, T max) {
  T n{};
  auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
  if (ec != std::errc() || end != v.data() + v.size() || n < min || n > max)
    throw ConfigError(std::string(key) + ": expected a number from " + std::to_string(min) +
                      " to " + std::to_string(max) + ", got '" + std::string(v) + "'");
  return n;
}

/// `v` if it is one of `choices`, else "KEY: expected a, b or c, got 'V'".
std::string parseChoice(std::string_view key, const std::string& v,
                        std::initializer_list<std::string_view> choices) {
  std::string expected;
  std::size_t i = 0;
  for (std::string_view c : choices) {
    if (c == v) return v;
    expected += (i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + std::string(c);
    ++i;
  }
  throw ConfigError(std::string(key) + ": expected " + expected + ", got '" + v + "'");
}

bool isBoolKey(std::string_view key) {
  return key == "read-only" || key == "union-default-graph" || key == "synchronous-full" ||
         key == "no-robot" || key == "query-nice-only" || key == "load-kb" || key == "no-kb" ||
         key == "no-ontology" || key == "robot-test-hooks";
}

double parseSpeed(std::string_view key, const std::string& v) {
  std::size_t used = 0;
  double x = 0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v.size() || !(x >= 0) || x > 1e6)
    throw ConfigError(std::string(key) + ": expected a number from 0 to 1000000, got '" + v + "'");
  return x;
}

}  // namespace

void applyOption(std::string_view key, std::string_view value, ServerConfig& c) {
  const std::string v(value);
  if (key == "db") {
    c.db = v;
  } else if (key == "bind") {
    c.bind = v;
  } else if (key == "port") {
    c.port = parseNumber<int>(key, v, 0, 65535);
  } else if (key == "token-file") {
    c.tokenFile = v;
  } else if (key == "read-only") {
    c.readOnly = parseBool(key, v);
  } else if (key == "union-default-graph") {
    c.unionDefaultGraph = parseBool(key, v);
  } else if (key == "max-body-bytes") {
    c.maxBodyBytes = parseNumber<std::size_t>(key, v, 1, std::numeric_limits<std::size_t>::max());
  } else if (key == "query-timeout-ms") {
    c.queryTimeoutMs = parseNumber<std::uint32_t>(key, v, 0, 86400000);
  } else if (key == "max-result-rows") {
    c.maxResultRows = parseNumber<std::uint64_t>(key, v, 0, UINT64_MAX);
  } else if (key == "max-concurrent-queries") {
    c.maxConcurrentQueries = parseNumber<int>(key, v, 1, 4096);
  } else if (key == "query-threads") {
    c.queryThreads = parseNumber<int>(key, v, 0, 4096);
  } else if (key == "query-nice-only") {
    c.queryNiceOnly = parseBool(key, v);
  } else if (key == "query-nice") {
    c.queryNice = parseNumber<int>(key, v, 0, 19);
  } else if (key == "retry-after") {
    c.retryAfterSeconds = parseNumber<int>(key, v, 0, 3600);
  } else if (key == "threads") {
    c.threads = parseNumber<int>(key, v, 2, 1024);
  } else if (key == "keep-alive-requests") {
    c.keepAliveRequests = parseNumber<int>(key, v, 1, 1000000);
  } else if (key == "keep-alive-timeout-ms") {
    c.keepAliveTimeoutMs = parseNumber<int>(key, v, 1, 3600000);
  } else if (key == "header-timeout-ms") {
    c.headerTimeoutMs = parseNumber<int>(key, v, 1, 3600000);
  } else if (key == "read-timeout-ms") {
    c.readTimeoutMs = parseNumber<int>(key, v, 1, 3600000);
  } else if (key == "body-timeout-ms") {
    c.bodyTimeoutMs = parseNumber<int>(key, v, 1, 86400000);
  } else if (key == "max-header-bytes") {
    c.maxHeaderBytes = parseNumber<std::size_t>(key, v, 1024, std::size_t{1} << 30);
  } else if (key == "max-connections-per-client") {
    c.maxConnectionsPerClient = parseNumber<int>(key, v, 0, 1000000);
  } else if (key == "cors-origin") {
    c.corsOrigin = v;
  } else if (key == "load-dir") {
    c.loadDir = v;
  } else if (key == "max-query-depth") {
    c.maxQueryDepth = parseNumber<unsigned>(key, v, 8, 100000);
  } else if (key == "max-tree-depth") {
    c.maxTreeDepth = parseNumber<std::size_t>(key, v, 1, 10000);
  } else if (key == "max-tree-nodes") {
    c.maxTreeNodes = parseNumber<std::size_t>(key, v, 1, 10000000);
  } else if (key == "retention") {
    try {
      c.retention = RetentionPolicy::parse(v).toString();
    } catch (const std::invalid_argument& e) {
      throw ConfigError(e.what());
    }
  } else if (key == "prune-interval-s") {
    c.pruneIntervalSeconds = parseNumber<std::uint32_t>(key, v, 0, 86400 * 365);
  } else if (key == "backup-dir") {
    c.backupDir = v;
  } else if (key == "group-commit-batch") {
    c.groupCommitMaxBatch = parseNumber<int>(key, v, 1, 100000);
  } else if (key == "cheap-query-us") {
    c.cheapQueryMicros = parseNumber<std::uint32_t>(key, v, 0, 1000000);
  } else if (key == "group-commit-gather-us") {
    c.groupCommitGatherMicros = parseNumber<int>(key, v, 0, 1000000);
  } else if (key == "page-size") {
    c.pageSize = parseNumber<int>(key, v, 512, 65536);
    if (!storage::isValidPageSize(c.pageSize))
      throw ConfigError("page-size: " + std::string(v) + " is not a power of two");
  } else if (key == "wal-cap-mib") {
    c.walCapMiB = parseNumber<int>(key, v, 0, 1 << 20);
  } else if (key == "realtime-priority") {
    c.realtimePriority = parseNumber<int>(key, v, 0, 99);
  } else if (key == "synchronous-full") {
    c.synchronousFull = parseBool(key, v);
  } else if (key == "log-level") {
    c.logLevel = parseChoice(key, v, {"error", "warn", "info", "debug"});
  } else if (key == "scene") {
    c.scene = v;
  } else if (key == "scenes-dir") {
    c.scenesDir = v;
  } else if (key == "sim-speed") {
    c.simSpeed = parseSpeed(key, v);
  } else if (key == "no-robot") {
    c.noRobot = parseBool(key, v);
  } else if (key == "sim") {
    c.sim = parseChoice(key, v, {"kinematic", "mujoco"});
  } else if (key == "robot") {
    c.robot = parseChoice(key, v, {"sim", "kortex"});
  } else if (key == "robot-address") {
    c.robotAddress = v;
  } else if (key == "robot-test-hooks") {
    c.robotTestHooks = parseBool(key, v);
  } else if (key == "kb") {
    c.kbDir = v;
  } else if (key == "load-kb") {
    c.loadKb = parseBool(key, v);
  } else if (key == "no-kb") {
    c.noKb = parseBool(key, v);
  } else if (key == "specify-method") {
    c.specifyMethod = parseChoice(key, v, {"symbolic", "canonical", "image", "combined"});
  } else if (key == "ontology-dir") {
    c.ontologyDir = v;
  } else if (key == "no-ontology") {
    c.noOntology = parseBool(key, v);
  } else if (key == "upstream") {
    if (!v.empty() && v.rfind("http://", 0) != 0)
      throw ConfigError("upstream: expected an http:// URL, got '" + v + "'");
    c.upstream = v;
  } else if (key == "upstream-token-file") {
    c.upstreamTokenFile = v;
  } else if (key == "upstream-graph-prefix") {
    c.upstreamGraphPrefix = v;
  } else if (key == "upstream-outbox-max-bytes") {
    c.upstreamOutboxMaxBytes = parseNumber<std::uint64_t>(key, v, 4096, UINT64_MAX);
  } else if (key == "upstream-batch-quads") {
    c.upstreamBatchQuads = parseNumber<std::size_t>(key, v, 1, 1000000);
  } else if (key == "service-allow") {
    if (v.rfind("http://", 0) != 0 && v.rfind("https://", 0) != 0)
      throw ConfigError("service-allow: expected an http:// or https:// URL prefix, got '" + v +
                        "'");
    c.serviceAllow.push_back(v);
  } else {
    throw ConfigError("unknown option '" + std::string(key) + "'");
  }
}

void applyConfigText(std::string_view text, ServerConfig& config, std::string_view origin) {
  unsigned lineNo = 0;
  while (!text.empty()) {
    auto nl = text.find('\n');
    std::string_view line = trim(text.substr(0, nl));
    text = nl == std::string_view::npos ? std::string_view{} : text.substr(nl + 1);
    ++lineNo;
    if (line.empty() || line.front() == '#') continue;
    auto eq = line.find('=');
    std::string where = std::string(origin) + ":" + std::to_string(lineNo) + ": ";
    if (eq == std::string_view::npos) throw ConfigError(where + "expected 'key = value'");
    std::string_view key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    if (value.size() >= 2 && value.front() == '"' && value.back() == '"')
      value = value.substr(1, value.size() - 2);
    if (key == "config") throw ConfigError(where + "a config file cannot include another");
    try {
      applyOption(key, value, config);
    } catch (const ConfigError& e) {
      throw ConfigError(where + e.what());
    }
  }
}

void applyConfigFile(const std::string& path, ServerConfig& config) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("cannot read config file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  applyConfigText(text.str(), config, path);
}

CommandLine parseCommandLine(const std::vector<std::string>& args) {
  CommandLine cl;
  for (std::size_t i = 0; i < args.size(); ++i)
    if (args[i] == "--config") {
      if (i + 1 >= args.size()) throw ConfigError("--config needs a value");
      applyConfigFile(args[i + 1], cl.config);
    }
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      cl.help = true;
      continue;
    }
    if (a.rfind("--", 0) != 0) throw ConfigError("unexpected argument '" + a + "'");
    std::string key = a.substr(2), value;
    if (auto eq = key.find('='); eq != std::string::npos) {
      value = key.substr(eq + 1);
      key.resize(eq);
    } else if (isBoolKey(key)) {
      value = "true";
    } else {
      if (i + 1 >= args.size()) throw ConfigError(a + " needs a value");
      value = args[++i];
    }
    if (key == "config") continue;
    applyOption(key, value, cl.config);
  }
  return cl;
}

std::string usage() {
  return R"(usage: rkgd [--config FILE] [options]

Serves an rkg store over HTTP: SPARQL 1.1 Protocol on /sparql, Graph Store Protocol on /data,
GET /health, GET /metrics, GET /stats. Every option is also a config-file key (key = value).
  --config FILE              read options from FILE first (flags override it)
  --db PATH                  SQLite store file (default data/rkg.db; created if missing)
  --bind ADDR                listen address (default 127.0.0.1)
  --port N                   TCP port (default 7878)
  --token-file FILE          bearer tokens (one a line) required on every write route
  --read-only                open the store read-only; writes get 403
  --union-default-graph      the default graph of queries is the union of all graphs
  --max-body-bytes N         larger request bodies get 413 (default 67108864)
  --query-timeout-ms N       query deadline, then 504 (default 30000; 0: none)
  --max-result-rows N        rows per answer, then the answer is cut (default 0: no limit)
  --max-concurrent-queries N beyond this many running queries, 503 + Retry-After (default 16)
  --query-threads N          queries that execute at once, the others wait their turn in
                             order (default 0: one per core); each runs at SCHED_IDLE
  --query-nice-only          query threads at nice 19 instead of SCHED_IDLE (queries get more
                             of a CPU that writes keep busy; writes wait longer for it)
  --query-nice N             the nice value of query threads (default 19). On a machine shared
                             with other work, SCHED_IDLE or nice 19 queries get almost no CPU
                             under its load: --query-nice-only --query-nice 0 runs them in
                             the normal class (the writer stays SCHED_FIFO)
  --cheap-query-us N         a query whose last run on a query thread took at most N us of
                             CPU (and answered at most 64 KiB) runs on the HTTP thread next
                             time, skipping the hand-off (default 1000; 0: never)
  --retry-after S            the Retry-After of a 503 (default 1)
  --threads N                HTTP worker threads at most, started as requests need them; a
                             connection holds one only while a request is served (idle and
                             slow connections wait in epoll) (default 64)
  --keep-alive-requests N    requests on one connection before it is closed (default 1000)
  --keep-alive-timeout-ms N  a connection with no request under way is closed after this
                             (default 5000)
  --header-timeout-ms N      a request's head (request line and headers) must arrive within
                             this from its first byte, else 408 (default 10000)
  --read-timeout-ms N        a wait for more of a request body longer than this fails the
                             request (default 5000)
  --body-timeout-ms N        a whole request body must arrive within this, else 408 (default
                             60000)
  --max-header-bytes N       a larger request head gets 431 (default 65536)
  --max-connections-per-client N
                             open connections of one client address: beyond, its oldest idle
                             one is closed, or the new one gets 503 when none is idle
                             (default 256; 0: no cap)
  --cors-origin ORIGIN       send Access-Control-Allow-Origin: ORIGIN (default: no CORS)
  --load-dir DIR             LOAD <file:...> may read files under DIR only (default: no LOAD)
  --retention POLICY         raw tick events (the history graphs <graphs>history/<id>) kept:
                             forever (default), days:N (history of tasks that ended N days
                             ago is dropped) or tasks:N (the N most recent tasks keep theirs);
                             task graphs, abstracted experience and the knowledge base stay.
                             Applied every prune-interval-s, by POST /admin/prune and by
                             rkg prune; space is given back by incremental vacuum
  --prune-interval-s N       how often rkgd applies the retention policy (default 3600; 0:
                             never by itself)
  --backup-dir DIR           where POST /admin/backup writes (default: backups/ beside the db)
  --max-query-depth N        a query or update nested (or chained: FILTER(1+1+...), UNION
                             branches, ...) deeper than N gets 400 naming the limit; every
                             stage of the engine recurses at most this deep (default 400)
  --group-commit-batch N     writes that may share one commit (default 64)
  --group-commit-gather-us N once a queued write (a tick's events) reaches an idle writer,
                             wait up to N microseconds for more before committing: ticks that
                             share a commit share its log pages (2000 at 1 kHz: a third of
                             the log writes, +1.5 ms per tick). Default 0: commit at once
  --synchronous-full         fsync every commit (survives power loss; slower)
  --page-size N              page size of a new store file, bytes (power of two, 512-65536;
                             default 1024: each commit writes every page it touched whole to
                             the log, and small pages write less; a file keeps its own)
  --wal-cap-mib N            once the write-ahead log is this large, new queries wait (at most
                             2 s) for the running ones to end so that it can start over
                             (default 1024; 0: never wait, the log grows while queries overlap)
  --realtime-priority N      the writer thread and the executor thread (while it ticks in real
                             time) run in the SCHED_FIFO class at this priority, so that a
                             write or a tick due is not held up by queries (default 5; 0: the
                             normal class). Needs CAP_SYS_NICE or an RLIMIT_RTPRIO of at least
                             N (LimitRTPRIO= in the systemd unit); without, a warning and the
                             normal class
  --log-level LEVEL          error, warn, info or debug (default info)

Robot and task specification (the executor's):
  --scene FILE               default simulator scene of a task that names none, when it has
                             every object the task's tree names (default marker_pen.json; else
                             the first scene of --scenes-dir that has them). A JSON task may say
                             "scene": "lemon_bowl.json", "seed": N
  --scenes-dir DIR           scene files (default drivers/scenes of the source tree)
  --sim-speed X              virtual seconds of the simulated world per wall second (default 1:
                             in step with the wall clock; 10: ten times faster; 0: as fast as
                             the CPU allows). Behaviour-tree ticks follow the same clock
  --no-robot                 no robot action nodes (Servo, Approach, Grasp, Release, Retreat);
                             tasks tick in real time
  --sim NAME                 the robot simulator: kinematic or mujoco (default: mujoco where
                             its driver is built; this build's MuJoCo driver is not wired in
                             yet, so the default is kinematic and --sim mujoco is refused)
  --robot kortex             drive the real Gen3 through the Kortex API instead (a build with
                             -DRKG_WITH_KORTEX=ON); --robot-address IP (default 192.168.1.10)
  --robot-test-hooks         POST /robot/test/stall and /robot/test/fault (tests only)
  --kb DIR                   knowledge base loaded, when its graphs are absent, as the first
                             context-only task needs it (default ontology/kb of the source tree)
  --load-kb                  load it at start-up instead (still only when absent)
  --no-kb                    neither load the knowledge base nor specify tasks from it
  --max-tree-depth N         a task whose behaviour tree has more than N levels is refused
                             with 400 before it is stored (default 64)
  --max-tree-nodes N         likewise for more than N nodes in all (default 10000)
  --specify-method M         symbolic, canonical, image or combined (default combined): how a
                             task submitted with only a context is specified (POST /tasks
                             {"context": "grasp the marker pen"}); the reply explains the choice
  --ontology-dir DIR         sem.ttl, kgs.ttl and prefixes.ttl, loaded at start-up into the
                             graph https://w3id.org/rkg/graph/ontology when they changed
                             (default ontology/ of the source tree; installed: share/rkg/ontology)
  --no-ontology              do not load the schema graph

Fleet (replication and federation):
  --upstream URL             replicate every committed change to this SPARQL 1.1 Update
                             endpoint (INSERT DATA / DELETE DATA in commit order, from a durable
                             outbox in the store written in the same transaction; default: off)
  --upstream-token-file FILE bearer token for the upstream (its first line)
  --upstream-graph-prefix IRI
                             upstream graph = IRI + local graph IRI (the default graph: IRI +
                             "default"; blank nodes: IRI + ".well-known/genid/" + id). Default:
                             graphs keep their names
  --upstream-outbox-max-bytes N
                             the outbox's cap (default 268435456); once full, changed graphs are
                             replaced whole upstream instead; /health and /metrics warn at 80%
  --upstream-batch-quads N   quads in one update request at most (default 500; a 413 or 400
                             answer halves it: Virtuoso 7.2 refuses ~1,500 and more)
  --service-allow PREFIX     SERVICE may call endpoints whose URL starts with PREFIX
                             (repeatable; default: SERVICE is refused with 403)
)";
}

std::vector<std::string> readTokenFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("cannot read token file " + path);
  std::vector<std::string> tokens;
  std::string line;
  while (std::getline(in, line)) {
    std::string_view t = trim(line);
    if (t.empty() || t.front() == '#') continue;
    tokens.emplace_back(t);
  }
  if (tokens.empty()) throw ConfigError("token file " + path + " holds no token");
  return tokens;
}

}  // namespace rkg::server
