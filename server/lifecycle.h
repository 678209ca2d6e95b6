// SPDX-License-Identifier: MIT
// History lifecycle (issue 17 point 3): the retention policy, pruning raw tick events, and
// online backups (rkg backup, rkg prune, POST /admin/backup, POST /admin/prune).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "storage/quad_store.h"

namespace rkg::server {

/// What raw tick history is kept (config key `retention`). Raw tick events are the history
/// graphs `<graphs>history/<id>`; task graphs (`…/task/<id>`), the abstracted experience
/// (`…/kb/<id>`), the knowledge base and every other graph are kept forever. A task that has
/// not ended (Queued, Executing, or no state) keeps its history whatever the policy.
struct RetentionPolicy {
  enum class Kind { Forever, Days, Tasks };
  Kind kind = Kind::Forever;
  std::uint64_t n = 0;
  /// "forever", "days:N" (history of tasks that ended N days ago or earlier is dropped) or
  /// "tasks:N" (the history of the N most recently submitted tasks is kept). Throws
  /// std::invalid_argument naming the expected forms.
  static RetentionPolicy parse(std::string_view text);
  std::string toString() const;
};

struct PruneOptions {
  /// The graph names' prefix (executor::task::Namespaces::graphs).
  std::string graphPrefix = "https://w3id.org/rkg/graph/";
  /// Quads deleted by the first write transaction; later steps size themselves so that each
  /// takes about targetStepMs (between 100 and 20,000 quads): the writer is held that long
  /// per step, so a tick's commit waits for one step at most.
  std::size_t batchQuads = 1000;
  double targetStepMs = 20;
  /// Freed pages returned to the file system per write transaction (incremental vacuum).
  std::size_t vacuumPages = 2000;
  /// "Now", for days:N.
  std::chrono::system_clock::time_point now = std::chrono::system_clock::now();
  bool dryRun = false;  ///< list what would go, change nothing
};

struct PruneReport {
  std::vector<std::string> graphs;  ///< history graphs dropped (or, dry run, to be dropped)
  std::uint64_t quads = 0;          ///< quads deleted
  std::uint64_t transactions = 0;   ///< write transactions used
  /// The longest write transaction's own work (the writer is held that long, plus its commit).
  double longestStepMs = 0;
  /// The longest wait of one step from submission to durable commit (queueing included).
  double longestRunMs = 0;
  double seconds = 0;
  bool incrementalVacuum = false;   ///< the store has auto_vacuum = INCREMENTAL
  std::uint64_t vacuumedPages = 0;  ///< pages given back to the file system
  std::uint64_t freePages = 0;      ///< free pages left in the file (reused by later writes)
  std::uint64_t pageSize = 0;
  std::string toJson() const;
};

/// Runs one write transaction and returns once it is durable: WriterQueue::run in rkgd, a
/// direct QuadStore::write in rkg prune.
using WriteRunner = std::function<void(const std::function<void(storage::WriteTxn&)>&)>;

/// Applies `policy`: finds the history graphs it drops (from a snapshot of `store`), deletes
/// their quads in steps of options.batchQuads quads (each its own transaction through
/// `write`), drops the emptied graphs, then, on a store with auto_vacuum = INCREMENTAL, gives
/// the freed pages back in steps of options.vacuumPages. Throws storage::StorageError.
PruneReport prune(const storage::QuadStore& store, const WriteRunner& write,
                  const RetentionPolicy& policy, const PruneOptions& options = {});

/// `rkg backup --db PATH --out FILE [--overwrite]` and `rkg prune --db PATH ...`: exit status.
int backupMain(const std::vector<std::string>& args);
int pruneMain(const std::vector<std::string>& args);

}  // namespace rkg::server
