// SPDX-License-Identifier: MIT
// The hot-range cache: a predicate's quads in sorted in-memory arrays, shared by the read
// transactions of one data version, and the searches that answer scans from them.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "storage/detail/scan.h"
#include "storage/quad_store.h"

namespace rkg::storage::detail {

/// The quads of one predicate in memory, sorted by (a, b, g) in signed id order (SQLite's).
struct HotRun {
  TermId p = 0;
  bool bySubject = false;  ///< rows are (s, o, g); else (o, s, g)
  std::vector<HotRow> rows;
  /// (graph, rows of it), sorted by graph.
  std::vector<std::pair<TermId, std::uint64_t>> graphRows;
  std::size_t bytes() const {
    return rows.capacity() * sizeof(HotRow) + graphRows.capacity() * sizeof(graphRows[0]) +
           sizeof(HotRun);
  }
  /// Whether a scan of graph `g` alone (nothing else bound) reads this array rather than
  /// SQLite's GSPO range of the graph: an array row filtered out costs a few instructions, a
  /// quad from SQLite ~1,000, so the graph must hold at least 1/16 of the array.
  bool servesGraph(TermId g) const {
    auto it = std::lower_bound(graphRows.begin(), graphRows.end(), g,
                               [](const auto& e, TermId x) { return e.first < x; });
    const std::uint64_t n = it != graphRows.end() && it->first == g ? it->second : 0;
    return n > 0 && n * 16 >= rows.size();
  }
};

/// One array of a view and the oldest data version it holds the predicate's quads for: the
/// predicate is the same in every version from `from` to the view's.
struct HotEntry {
  std::shared_ptr<const HotRun> run;
  std::uint64_t from = 0;
};

/// The arrays of one data version (immutable once published; a build publishes a copy).
struct HotView {
  std::uint64_t version = 0;
  std::unordered_map<std::uint64_t, HotEntry> runs;
  std::size_t bytes = 0;
  /// The array for `key` if it holds a snapshot of data version `v` (v <= version).
  const HotRun* find(std::uint64_t key, std::uint64_t v) const {
    auto it = runs.find(key);
    return it != runs.end() && it->second.from <= v ? it->second.run.get() : nullptr;
  }
};

/// The cross-transaction cache of hot arrays, shared by the pool's read connections. Holds
/// arrays of the newest data version it has seen. A newer version keeps the arrays of the
/// predicates that no commit since changed (the store's writer tells the cache, before each
/// COMMIT, which predicates it changed: noteCommit) and drops the others; a version the
/// writer did not announce (another process wrote the file) drops them all. Snapshots of an
/// older version use the arrays whose predicate has not changed since.
class HotCache {
 public:
  HotCache(std::size_t capBytes, std::uint64_t minDemand) : cap_(capBytes), min_(minDemand) {}
  static std::uint64_t key(TermId p, bool bySubject) { return (p << 1) | (bySubject ? 1 : 0); }
  /// Changes whenever the published arrays change.
  std::uint64_t epoch() const { return epoch_.load(std::memory_order_acquire); }
  /// The arrays for `version` (null when it is older than the cache's). A newer version
  /// drops the arrays and the demand of the old one.
  std::shared_ptr<const HotView> view(std::uint64_t version);
  enum class Want { No, Size, Build };
  /// Adds scan cost for `key`. Build: the caller should build the array now (it is claimed:
  /// call publish() with it, or with null to give up; only with `claim`). Size: enough
  /// demand to matter, but the predicate's size is not known yet: call setSize().
  Want demand(std::uint64_t version, std::uint64_t key, std::uint64_t units, bool claim);
  void setSize(std::uint64_t version, std::uint64_t key, std::uint64_t size);
  /// Whether `key` is not held but its predicate's other order is (so that a scan needing it
  /// builds it at once from that one).
  bool derivable(std::uint64_t version, std::uint64_t key) const;
  /// Bytes still free for `version`.
  std::size_t budget(std::uint64_t version) const;
  /// Publishes a built array (null: the build was refused). Returns the new view, or null
  /// when the cache moved on to a newer version meanwhile.
  std::shared_ptr<const HotView> publish(std::uint64_t version, std::uint64_t key,
                                         std::shared_ptr<const HotRun> run);
  HotCacheStats stats() const;
  /// The writer, inside the transaction that commits `version`, before COMMIT: it changed
  /// the quads of `predicates` (or of any predicate: `all`).
  void noteCommit(std::uint64_t version, const std::vector<TermId>& predicates, bool all);
  /// The writer: a COMMIT failed after noteCommit (its version may be another's now).
  void noteFailure();

 private:
  void resetTo(std::uint64_t version);  // mutex held
  /// Moves the view on to `version`, keeping what did not change (mutex held).
  void advanceTo(std::uint64_t version);
  /// The last version at which `p` may have changed (mutex held).
  std::uint64_t changedAt(TermId p) const {
    auto it = lastChange_.find(p);
    return std::max(allChanged_, it == lastChange_.end() ? 0 : it->second);
  }
  std::unordered_map<TermId, std::uint64_t> lastChange_;
  std::uint64_t allChanged_ = 0;  // every predicate may have changed at this version
  std::uint64_t lastNoted_ = 0;   // the newest version the writer announced
  struct Demand {
    std::uint64_t units = 0;          // scan cost so far at this version
    std::uint64_t size = UINT64_MAX;  // the cost of building (about its quads), once known
    bool claimed = false, refused = false;
  };
  const std::size_t cap_;
  const std::uint64_t min_;
  mutable std::mutex mu_;
  std::shared_ptr<const HotView> view_;
  std::unordered_map<std::uint64_t, Demand> demand_;
  std::atomic<std::uint64_t> epoch_{0};
  HotCacheStats stats_;
};

/// Scans cost this much per index probe (a B-tree descent), in quads read.
constexpr std::uint64_t kProbeUnits = 3;
/// Scan costs are reported to the shared cache in chunks of this many units (or at the end of
/// the transaction), so that a cursor costs no lock.
constexpr std::uint64_t kFlushUnits = 4096;

/// Which hot array answers a scan shape in the order its index gives: 1 (o, s, g) rows, 2 (s,
/// o, g) rows, 0 none. One graph's quads of a predicate come from SQLite's GSPO range in (s, o)
/// order: the (s, o, g) array filtered by the graph gives that order, and is used when the
/// graph holds enough of the array (graphOnly, HotRun::servesGraph).
inline int hotOrderFor(unsigned m) {
  if (!(m & kP)) return 0;
  if (m & kS) return 2;
  if (m & (kO | kRange)) return 1;
  return (m & kG) ? 2 : 1;
}

/// The shape binds the predicate and one graph only.
inline bool graphOnly(unsigned m) { return m == (kP | kG); }

/// Whether `run` answers the pattern (a graph-only scan needs the graph's share).
inline bool runServes(const HotRun& run, const QuadPattern& q, unsigned m) {
  return !graphOnly(m) || run.servesGraph(*q.g);
}

/// The key the first search of a pattern is on (the array's first column), if any.
inline std::optional<std::int64_t> hotKey(const HotRun& run, const QuadPattern& q, unsigned m) {
  if (run.bySubject) return q.s ? std::optional<std::int64_t>(toSql(*q.s)) : std::nullopt;
  if (m & kO) return toSql(*q.o);
  if (m & kRange) return toSql(q.objectRange->first);
  return std::nullopt;
}

/// The rows of `run` matching the bound positions of `q` (graphs are filtered by the cursor).
/// `from`: a position no later than the first row of the key (rows before it are below it).
std::pair<const HotRow*, const HotRow*> hotBounds(const HotRun& run, const QuadPattern& q,
                                                  unsigned m, const HotRow* from = nullptr);

}  // namespace rkg::storage::detail
