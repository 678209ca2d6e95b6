// SPDX-License-Identifier: MIT
// The execution context of one query: snapshot, dataset, deadline, cancellation, term cache.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "query/error.h"
#include "query/expr/functions.h"
#include "storage/quad_store.h"

namespace rkg::query::eval {

using storage::Term;
using storage::TermId;

/// The RDF dataset a query runs against, as term ids of the store.
struct Dataset {
  /// Without FROM: the default graph is the union of all graphs instead of the store's own.
  bool unionDefault = false;
  /// FROM: the default graph is the merge of these graphs.
  std::optional<std::vector<TermId>> defaultGraphs;
  /// FROM NAMED: only these named graphs are visible to GRAPH.
  std::optional<std::vector<TermId>> namedGraphs;
};

/// The ids of the graphs named `iris` that the store holds, sorted and distinct (FROM, FROM
/// NAMED and their protocol and update equivalents).
std::vector<TermId> graphIds(const storage::Snapshot& snap, const std::vector<std::string>& iris);

class ServiceClient;  // query/eval/service.h

/// Ids with this tag are terms computed by the query and absent from the store.
inline constexpr unsigned kLocalTag = 7;
inline bool isLocalId(TermId id) { return (id & 7u) == kLocalTag; }

/// Per-query state shared by all operators. Not thread-safe: one query, one thread.
class ExecContext {
 public:
  using Clock = std::chrono::steady_clock;
  ExecContext(const storage::Snapshot& snapshot, Dataset dataset, std::string baseIri = {},
              std::optional<Clock::time_point> deadline = {},
              const std::atomic<bool>* cancel = nullptr);

  const storage::Snapshot& snapshot() const { return snap_; }
  static std::size_t hashId(TermId id) {
    std::uint64_t h = id * 0x9e3779b97f4a7c15ull;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
  const Dataset& dataset() const { return dataset_; }
  expr::FunctionContext& functions() { return functions_; }

  /// The term of an id (store, inline or query-local), decoded once per query.
  const Term& term(TermId id) {
    if (isLocalId(id)) return locals_[id >> 3];
    if (id == 0) return decodeSlow(id);  // not a term: the store reports the error
    const std::size_t mask = index_.size() - 1;
    for (std::size_t i = hashId(id) & mask;; i = (i + 1) & mask) {
      const auto& e = index_[i];
      if (e.first == id) return terms_[e.second];
      if (e.first == 0) return decodeSlow(id);
    }
  }
  /// The id of a term: inline, the store's, or a fresh query-local one. Equal terms always get
  /// the same id, so joins and DISTINCT stay comparisons of ids.
  TermId intern(const Term& t);
  /// The id of a term known to the store or to this query, without creating one.
  std::optional<TermId> find(const storage::TermView& t);
  std::optional<TermId> find(const Term& t) { return find(t.view()); }

  /// Throws DeadlineExceeded / QueryCancelled; cheap enough to call per row.
  void check() {
    if (++ticks_ % 256 == 0) checkNow();
  }
  void checkNow();
  std::optional<Clock::time_point> deadline() const { return deadline_; }
  /// How SERVICE reaches other endpoints (query/eval/service.h); null: SERVICE fails.
  const ServiceClient* services = nullptr;

 private:
  // The key of `t` in ids_, built in keyBuf_ (no allocation per look-up).
  std::string_view key(const storage::TermView& t);
  struct KeyHash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
  };
  const Term& decodeSlow(TermId id);
  const storage::Snapshot& snap_;
  Dataset dataset_;
  expr::FunctionContext functions_;
  std::optional<Clock::time_point> deadline_;
  const std::atomic<bool>* cancel_;
  std::uint64_t ticks_ = 0;
  // Decoded terms: an open-addressing index (id -> position in `terms_`, 0 = empty slot)
  // over stable deque storage, so a large answer costs no per-term map node.
  std::vector<std::pair<TermId, std::uint32_t>> index_;
  std::deque<Term> terms_;
  std::deque<Term> locals_;
  std::unordered_map<std::string, TermId, KeyHash, std::equal_to<>> ids_;
  std::string keyBuf_;
};

/// ORDER BY comparison of two ids (0 = unbound) in SPARQL's term order; inline numbers and
/// dateTimes compare without decoding.
int compareIds(ExecContext& ctx, TermId a, TermId b);

}  // namespace rkg::query::eval
