// SPDX-License-Identifier: MIT
// rkgd's configuration: defaults, the config file format and the command-line flags.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rkg::server {

/// A bad option value, an unknown option or an unreadable config file.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Everything rkgd can be told. Each field has a config-file key and a flag of the same name
/// (`key = value` in the file, `--key value` on the command line; booleans take
/// true/false/yes/no/on/off/1/0 in the file and are bare flags on the command line).
struct ServerConfig {
  std::string db = "data/rkg.db";         ///< db: the SQLite store file
  std::string bind = "127.0.0.1";         ///< bind: listen address
  int port = 7878;                        ///< port: TCP port (0: any free port)
  std::string tokenFile;                  ///< token-file: bearer tokens, one a line
  bool readOnly = false;                  ///< read-only: refuse every write
  bool unionDefaultGraph = false;         ///< union-default-graph: default graph = all graphs
  std::size_t maxBodyBytes = 64u << 20;   ///< max-body-bytes: larger requests get 413
  std::uint32_t queryTimeoutMs = 30000;   ///< query-timeout-ms: deadline, then 504 (0: none)
  std::uint64_t maxResultRows = 0;        ///< max-result-rows: rows per answer (0: no limit)
  int maxConcurrentQueries = 16;          ///< max-concurrent-queries: beyond, 503
  int queryThreads = 0;                   ///< query-threads: queries executing at once (0: cores)
  bool queryNiceOnly = false;             ///< query-nice-only: nice only, not SCHED_IDLE
  int queryNice = 19;                     ///< query-nice: the nice value of query threads
  std::uint32_t cheapQueryMicros = 1000;  ///< cheap-query-us: HTTP-thread runs (0: none)
  int retryAfterSeconds = 1;              ///< retry-after: Retry-After of a 503
  int threads = 64;                       ///< threads: HTTP worker threads at most
  int keepAliveRequests = 1000;           ///< keep-alive-requests: requests per connection
  int keepAliveTimeoutMs = 5000;          ///< keep-alive-timeout-ms: idle connection closed
  int headerTimeoutMs = 10000;            ///< header-timeout-ms: a request head, then 408
  int readTimeoutMs = 5000;               ///< read-timeout-ms: one wait for body bytes
  int bodyTimeoutMs = 60000;              ///< body-timeout-ms: a whole body, then 408
  std::size_t maxHeaderBytes = 65536;     ///< max-header-bytes: a larger head gets 431
  int maxConnectionsPerClient = 256;      ///< max-connections-per-client (0: no cap)
  std::string corsOrigin;                 ///< cors-origin: Access-Control-Allow-Origin (off)
  std::string loadDir;                    ///< load-dir: folder LOAD <file:...> may read (off)
  unsigned maxQueryDepth = 400;           ///< max-query-depth: deepest query/update AST, then 400
  std::size_t maxTreeDepth = 64;          ///< max-tree-depth: levels of a task's tree, then 400
  std::size_t maxTreeNodes = 10000;       ///< max-tree-nodes: nodes of a task's tree, then 400
  // History lifecycle (issue 17): retention of raw tick events, backups.
  std::string retention = "forever";          ///< retention: forever, days:N or tasks:N
  std::uint32_t pruneIntervalSeconds = 3600;  ///< prune-interval-s: rkgd prunes this often
  std::string backupDir;  ///< backup-dir: POST /admin/backup's folder (default: <db dir>/backups)
  int groupCommitMaxBatch = 64;     ///< group-commit-batch: writes sharing a commit
  int groupCommitGatherMicros = 0;  ///< group-commit-gather-us: wait for more (0: no wait)
  bool synchronousFull = false;     ///< synchronous-full: fsync every commit (power loss)
  int pageSize = 1024;              ///< page-size: of a new store file, bytes
  int walCapMiB = 1024;             ///< wal-cap-mib: the log gate's cap (0: no gate)
  int realtimePriority = 5;         ///< realtime-priority: SCHED_FIFO of writer/executor (0: off)
  std::string logLevel = "info";    ///< log-level: error, warn, info, debug
  // The executor's robot, knowledge base and schema graph. An empty directory means the
  // built-in default (the source tree's, or the installed share/rkg one).
  std::string scene = "marker_pen.json";   ///< scene: default simulator scene of a task
  std::string scenesDir;                   ///< scenes-dir: scene files
  double simSpeed = 1;                     ///< sim-speed: virtual seconds per wall second (0: max)
  bool noRobot = false;                    ///< no-robot: no robot action nodes, real-time ticks
  std::string sim;                         ///< sim: robot simulator (empty: the drivers' default)
  std::string robot;                       ///< robot: "kortex" drives the real arm instead
  std::string robotAddress;                ///< robot-address: the real arm's address
  bool robotTestHooks = false;             ///< robot-test-hooks: POST /robot/test/* (tests)
  std::string kbDir;                       ///< kb: the knowledge base loaded when first needed
  bool loadKb = false;                     ///< load-kb: load it at start-up instead
  bool noKb = false;                       ///< no-kb: no knowledge base, no specification
  std::string specifyMethod = "combined";  ///< specify-method: symbolic|canonical|image|combined
  std::string ontologyDir;                 ///< ontology-dir: sem.ttl, kgs.ttl, prefixes.ttl
  bool noOntology = false;                 ///< no-ontology: do not load the schema graph
  // Fleet (issue 16): replication to an upstream SPARQL 1.1 Update endpoint, and SERVICE.
  std::string upstream;             ///< upstream: the update endpoint's URL (empty: off)
  std::string upstreamTokenFile;    ///< upstream-token-file: its bearer token (first line)
  std::string upstreamGraphPrefix;  ///< upstream-graph-prefix: prepended to graph IRIs
  std::uint64_t upstreamOutboxMaxBytes = std::uint64_t{256} << 20;  ///< upstream-outbox-max-bytes
  std::size_t upstreamBatchQuads = 500;   ///< upstream-batch-quads: quads a request at most
  std::vector<std::string> serviceAllow;  ///< service-allow: SERVICE URL prefixes (repeatable)
};

/// Applies `key = value` lines to `config`. Blank lines and lines starting with '#' are
/// ignored; values may be double-quoted. Throws ConfigError naming the line.
void applyConfigText(std::string_view text, ServerConfig& config, std::string_view origin);

/// Reads a config file into `config`; throws ConfigError when it cannot be read.
void applyConfigFile(const std::string& path, ServerConfig& config);

/// Sets one option by its key (as in the file and the flag without "--").
void applyOption(std::string_view key, std::string_view value, ServerConfig& config);

/// What the command line asked for.
struct CommandLine {
  ServerConfig config;
  bool help = false;
};

/// Parses argv: `--config FILE` is applied first (wherever it appears), then the other flags
/// in order, so flags override the file. Throws ConfigError.
CommandLine parseCommandLine(const std::vector<std::string>& args);

/// The usage text listing every flag.
std::string usage();

/// Reads bearer tokens: one per line, blank lines and '#' comments ignored. Throws ConfigError
/// when the file cannot be read or holds no token.
std::vector<std::string> readTokenFile(const std::string& path);

}  // namespace rkg::server
