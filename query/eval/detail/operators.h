// SPDX-License-Identifier: MIT
// The physical operators of rkg_query_eval (internal: the planner builds them).
#pragma once

#include <algorithm>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "query/algebra/algebra.h"
#include "query/eval/expression.h"
#include "query/eval/operator.h"

namespace rkg::query::eval::detail {

/// Which graph(s) a pattern is matched against.
struct GraphSpec {
  enum class Kind {
    Store,    ///< the store's default graph (g = 0)
    Union,    ///< all graphs merged (duplicates across graphs removed)
    Set,      ///< the merge of `set` (FROM)
    Fixed,    ///< one graph, `id`
    Var,      ///< GRAPH ?g: named graphs (those in `set` when given), bound to `slot`
    Nothing,  ///< no graph at all
  };
  Kind kind = Kind::Store;
  TermId id = 0;
  int slot = -1;
  std::shared_ptr<const std::vector<TermId>> set;  // sorted
  bool inSet(TermId g) const;
  std::string describe() const;
};

/// One position of a triple pattern: a constant id or a variable slot.
struct ScanTerm {
  bool isVar = false;
  int slot = -1;
  TermId id = 0;  // constant; 0 when the term is in neither store nor query
};

/// An inclusive object id range; `nonInlineOnly` keeps only dictionary terms (the
/// non-canonical literals a range filter must still see).
struct IdRange {
  TermId lo, hi;
  bool nonInlineOnly = false;
};

struct TriplePlan {
  ScanTerm s, p, o;
  std::vector<IdRange> ranges;  // object ranges from pushed-down filters (any match)
  std::string text;             // SSE of the pattern
};

/// A set of 64-bit hashes (open addressing, no allocation per element).
class HashSet64 {
 public:
  /// True when `v` was not in the set (0 is folded onto 1).
  bool insert(std::uint64_t v) {
    if (v == 0) v = 1;
    if ((size_ + 1) * 2 > slots_.size()) grow();
    const std::size_t mask = slots_.size() - 1;
    for (std::size_t i = (v ^ (v >> 29)) & mask;; i = (i + 1) & mask) {
      if (slots_[i] == v) return false;
      if (slots_[i] == 0) {
        slots_[i] = v;
        ++size_;
        return true;
      }
    }
  }
  void clear() {
    slots_.clear();
    size_ = 0;
  }

 private:
  void grow() {
    std::vector<std::uint64_t> old(std::max<std::size_t>(64, slots_.size() * 2), 0);
    old.swap(slots_);
    size_ = 0;
    for (std::uint64_t v : old)
      if (v) insert(v);
  }
  std::vector<std::uint64_t> slots_;
  std::size_t size_ = 0;
};

/// Term ids to dense indexes (open addressing, no allocation per element; 0 is a key too).
class IdIndex {
 public:
  /// The index stored for `k`; when there is none, stores and returns `fresh` (`added`).
  std::uint32_t findOrAdd(TermId k, std::uint32_t fresh, bool& added) {
    added = false;
    if (k == 0) {
      if (!hasZero_) {
        hasZero_ = added = true;
        zero_ = fresh;
      }
      return zero_;
    }
    if ((size_ + 1) * 2 > keys_.size()) grow();
    const std::size_t mask = keys_.size() - 1;
    for (std::size_t i = slotOf(k) & mask;; i = (i + 1) & mask) {
      if (keys_[i] == k) return vals_[i];
      if (keys_[i] == 0) {
        keys_[i] = k;
        vals_[i] = fresh;
        ++size_;
        added = true;
        return fresh;
      }
    }
  }

 private:
  static std::size_t slotOf(TermId k) {
    std::uint64_t h = k * 0x9e3779b97f4a7c15ull;
    return static_cast<std::size_t>(h ^ (h >> 32));
  }
  void grow() {
    std::vector<TermId> keys(std::max<std::size_t>(16, keys_.size() * 2), 0);
    std::vector<std::uint32_t> vals(keys.size());
    const std::size_t mask = keys.size() - 1;
    for (std::size_t j = 0; j < keys_.size(); ++j) {
      if (!keys_[j]) continue;
      std::size_t i = slotOf(keys_[j]) & mask;
      while (keys[i]) i = (i + 1) & mask;
      keys[i] = keys_[j];
      vals[i] = vals_[j];
    }
    keys_.swap(keys);
    vals_.swap(vals);
  }
  std::vector<TermId> keys_;
  std::vector<std::uint32_t> vals_;
  std::size_t size_ = 0;
  bool hasZero_ = false;
  std::uint32_t zero_ = 0;
};

/// Emits the seed once (the empty BGP).
class SingletonOp final : public Operator {
 public:
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void explain(std::string& out, int depth) const override;

 private:
  std::vector<TermId> row_;
  bool done_ = true;
};

/// Emits nothing.
class EmptyOp final : public Operator {
 public:
  explicit EmptyOp(std::string why) : why_(std::move(why)) { seedSafe = true; }
  void open(ExecContext&, const TermId*) override {}
  bool next(Batch&) override { return false; }
  void explain(std::string& out, int depth) const override;

 private:
  std::string why_;
};

/// A BGP as nested index-loop scans (depth first, streaming), in the planned order.
class BgpScanOp final : public Operator {
 public:
  BgpScanOp(std::vector<TriplePlan> triples, GraphSpec graph);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override;
  void explain(std::string& out, int depth) const override;

 private:
  using Key = std::array<TermId, 4>;
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ull;
      for (TermId x : k) h = (h ^ x) * 0xff51afd7ed558ccdull;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  struct Level {
    std::vector<TermId> row;  // bindings before this level's triple
    storage::QuadCursor cursor;
    std::size_t range = 0;
    bool open = false;
    storage::Quad prev;
    bool hasPrev = false;
    bool hot = false;  // the last scan came from the store's in-memory arrays
    // Matches of a pattern already scanned in this query are replayed from memory (the same
    // bindings reach inner levels again and again in cross products and repeated probes).
    const std::vector<storage::Quad>* replay = nullptr;
    std::size_t replayPos = 0;
    Key key{};
    bool recording = false;
    std::vector<storage::Quad> recorded;
  };
  static constexpr std::size_t kCacheLimit = 1u << 18;  // quads kept per operator
  bool openLevel(std::size_t i);
  bool advance(std::size_t i, TermId* outRow);
  bool advanceHot(Level& l, const TriplePlan& t, TermId* outRow);
  bool match(const TriplePlan& t, const storage::Quad& q, const TermId* in, TermId* outRow) const;
  std::vector<TriplePlan> triples_;
  GraphSpec graph_;
  ExecContext* ctx_ = nullptr;
  std::vector<Level> levels_;
  std::unordered_map<Key, std::vector<storage::Quad>, KeyHash> cache_;
  std::size_t cachedQuads_ = 0;
  HashSet64 seen_;  // hashes of the probe keys opened so far
  std::vector<TermId> result_;
  std::size_t depth_ = 0;
  std::size_t goal_ = 1;  // rows per batch: grows from 1 so ASK and LIMIT stop early
  bool done_ = true;
  bool dedupe_ = false;  // copies of a triple in several graphs count once
};

/// VALUES: rows compatible with the seed, merged with it.
class ValuesOp final : public Operator {
 public:
  explicit ValuesOp(std::vector<std::vector<TermId>> rows) : rows_(std::move(rows)) {
    seedSafe = true;
  }
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void explain(std::string& out, int depth) const override;

 private:
  std::vector<std::vector<TermId>> rows_;
  std::vector<TermId> seed_;
  std::size_t pos_ = 0;
};

/// For each left row, the right side opened with that row as seed (index nested loop join).
class BindJoinOp final : public Operator {
 public:
  BindJoinOp(OperatorPtr left, OperatorPtr right);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override;
  void explain(std::string& out, int depth) const override;

 private:
  OperatorPtr left_, right_;
  ExecContext* ctx_ = nullptr;
  Batch leftRows_, rightRows_;
  std::size_t leftPos_ = 0;
  std::size_t goal_ = 1;
  bool rightOpen_ = false, leftDone_ = false;
};

/// Hash table over materialized rows keyed on the given slots (chained through flat arrays:
/// no allocation per bucket). Rows are stored compactly: only the slots that some stored row
/// binds (a build side typically binds two or three of a plan's many slots).
class RowTable {
 public:
  void build(Operator& op, ExecContext& ctx, const TermId* seed, std::vector<int> keys);
  /// Calls f(storedRow) for each stored row that may be compatible with `row` (a full row);
  /// stored rows are read with merge() / compatible().
  template <class F>
  void probe(const TermId* row, F&& f) const {
    bool allBound = !keys_.empty();
    for (int k : keys_) allBound &= row[k] != 0;
    const std::size_t n = cols_.size();
    if (!allBound) {
      for (std::size_t i = 0; i < count_; ++i) f(data_.data() + i * n);
      return;
    }
    std::uint64_t h = kSeed;
    for (int k : keys_) h = mix(h, row[k]);
    for (std::uint32_t i = heads_[h & mask_]; i != 0; i = next_[i - 1]) {
      const TermId* r = data_.data() + (i - 1) * n;
      bool same = true;
      for (std::size_t k = 0; k < keys_.size(); ++k) same &= r[keyPos_[k]] == row[keys_[k]];
      if (same) f(r);
    }
  }
  /// `out` = the full row `l` merged with stored row `r`; false when they disagree.
  bool merge(const TermId* l, const TermId* r, TermId* out, std::size_t width) const {
    std::copy(l, l + width, out);
    for (std::size_t c = 0; c < cols_.size(); ++c) {
      const TermId v = r[c];
      if (!v) continue;
      TermId& cell = out[cols_[c]];
      if (cell && cell != v) return false;
      cell = v;
    }
    return true;
  }
  /// For MINUS: whether `l` and stored row `r` share a bound variable and agree on all shared.
  bool sharesAndAgrees(const TermId* l, const TermId* r) const {
    bool shared = false;
    for (std::size_t c = 0; c < cols_.size(); ++c) {
      const TermId a = l[cols_[c]], b = r[c];
      if (a && b) {
        if (a != b) return false;
        shared = true;
      }
    }
    return shared;
  }
  std::size_t size() const { return count_; }

 private:
  static constexpr std::uint64_t kSeed = 0x9e3779b97f4a7c15ull;
  static std::uint64_t mix(std::uint64_t h, TermId v) {
    h ^= v;
    h *= 0xff51afd7ed558ccdull;
    return h ^ (h >> 33);
  }
  void addColumns(const std::vector<int>& more);
  std::vector<int> keys_;
  std::vector<std::size_t> keyPos_;  // position of each key in cols_
  std::vector<int> cols_;            // the stored slots, ascending
  std::vector<TermId> data_;         // count_ rows of cols_.size() ids
  std::size_t count_ = 0;
  std::vector<std::uint32_t> heads_, next_;  // 1-based row indexes, 0 ends a chain
  std::uint64_t mask_ = 0;
};

/// Join by hashing the right side (for right sides that cannot be probed by binding).
class HashJoinOp final : public Operator {
 public:
  /// With `buildVars` (the slots the right side can see), the hash table is kept across
  /// opens whose seed agrees on them (a build side probed from a bind join is built once).
  HashJoinOp(OperatorPtr left, OperatorPtr right, std::vector<int> keys,
             std::vector<int> buildVars = {}, bool reuse = false);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override;
  void explain(std::string& out, int depth) const override;

 private:
  OperatorPtr left_, right_;
  std::vector<int> keys_, buildVars_;
  bool reuse_;
  RowTable table_;
  ExecContext* ctx_ = nullptr;
  bool built_ = false;
  std::vector<TermId> builtFor_;
  Batch in_;
};

/// Merge join of two scans whose rows both come in index order of the join variable `slot`
/// (signed id order, as SQLite sorts them): no hash table, no index probe per row. When the
/// seed binds a variable of either side (EXISTS, a bind join's probe) the index order no
/// longer follows, and the right side is probed per left row instead.
class MergeJoinOp final : public Operator {
 public:
  MergeJoinOp(OperatorPtr left, OperatorPtr right, int slot, std::vector<int> vars);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override;
  void explain(std::string& out, int depth) const override;

 private:
  // The current row of a side, reading its next batch when needed; false at its end.
  static bool peek(Operator& op, Batch& b, std::size_t& pos, bool& done);
  bool nextProbed(Batch& out);
  OperatorPtr left_, right_;
  int slot_;
  std::vector<int> vars_;  // the variables of both sides
  ExecContext* ctx_ = nullptr;
  bool probed_ = false;
  Batch lb_, rb_, group_;  // group_: the right rows whose key is groupKey_
  std::size_t lpos_ = 0, rpos_ = 0;
  bool ldone_ = true, rdone_ = true, haveGroup_ = false, rightOpen_ = false;
  std::int64_t groupKey_ = 0;
  std::vector<TermId> merged_;
};

/// OPTIONAL: LeftJoin(left, right, filter). With `bindRight` the right side is probed per
/// left row with it as seed, otherwise it is hashed once.
class LeftJoinOp final : public Operator {
 public:
  LeftJoinOp(OperatorPtr left, OperatorPtr right, std::vector<CompiledExpr> filter,
             std::vector<int> keys, bool bindRight, std::string filterText);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override;
  void explain(std::string& out, int depth) const override;

 private:
  bool pass(const TermId* merged);
  OperatorPtr left_, right_;
  std::vector<CompiledExpr> filter_;
  std::vector<int> keys_;
  bool bindRight_;
  std::string filterText_;
  RowTable table_;
  ExecContext* ctx_ = nullptr;
  Batch in_, rb_;
  std::vector<TermId> merged_;
};

/// MINUS: left rows with no compatible right row sharing a variable.
class MinusOp final : public Operator {
 public:
  /// `probe`: instead of hashing the right side once, open it with each left row as its seed
  /// (it must be seed-safe and share a certain variable with the left): any row removes it.
  MinusOp(OperatorPtr left, OperatorPtr right, std::vector<int> keys, bool probe = false);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override;
  void explain(std::string& out, int depth) const override;

 private:
  bool matches(const TermId* l);
  OperatorPtr left_, right_;
  std::vector<int> keys_;
  bool probe_;
  RowTable table_;
  Batch probed_;
  ExecContext* ctx_ = nullptr;
  Batch in_;
};

class UnionOp final : public Operator {
 public:
  UnionOp(OperatorPtr left, OperatorPtr right);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override;
  void explain(std::string& out, int depth) const override;

 private:
  OperatorPtr left_, right_;
  ExecContext* ctx_ = nullptr;
  std::vector<TermId> seed_;
  int side_ = 0;
};

class FilterOp final : public Operator {
 public:
  FilterOp(OperatorPtr input, std::vector<CompiledExpr> exprs, std::string text);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override { input_->close(); }
  void explain(std::string& out, int depth) const override;

 private:
  OperatorPtr input_;
  std::vector<CompiledExpr> exprs_;
  std::string text_;
  ExecContext* ctx_ = nullptr;
  Batch in_;
};

/// One BIND / SELECT expression of an ExtendOp.
struct Assignment {
  int slot;
  CompiledExpr expr;
  std::string text;
};

/// A chain of Extends evaluated per row in order (one solution scope for BNODE(label)).
class ExtendOp final : public Operator {
 public:
  ExtendOp(OperatorPtr input, std::vector<Assignment> assignments);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override { input_->close(); }
  void explain(std::string& out, int depth) const override;

 private:
  OperatorPtr input_;
  std::vector<Assignment> assignments_;
  ExecContext* ctx_ = nullptr;
};

/// Keeps the projected slots, clears the others (sub-select scoping).
class ProjectOp final : public Operator {
 public:
  ProjectOp(OperatorPtr input, std::vector<int> slots, std::string text);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override { input_->close(); }
  void explain(std::string& out, int depth) const override;

 private:
  OperatorPtr input_;
  std::vector<int> slots_;
  std::vector<bool> keep_;
  std::string text_;
};

class DistinctOp final : public Operator {
 public:
  DistinctOp(OperatorPtr input, bool reduced);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override;
  void explain(std::string& out, int depth) const override;

 private:
  struct Hash {
    std::size_t operator()(const std::vector<TermId>& v) const;
  };
  OperatorPtr input_;
  bool reduced_;
  std::unordered_map<std::vector<TermId>, char, Hash> seen_;
  Batch in_;
};

class SliceOp final : public Operator {
 public:
  SliceOp(OperatorPtr input, std::uint64_t offset, std::optional<std::uint64_t> limit);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override { input_->close(); }
  void explain(std::string& out, int depth) const override;

 private:
  OperatorPtr input_;
  std::uint64_t offset_;
  std::optional<std::uint64_t> limit_;
  std::uint64_t skipped_ = 0, emitted_ = 0;
  Batch in_;
};

struct SortKey {
  CompiledExpr expr;
  bool descending = false;
};

/// ORDER BY; with `topK` only the first topK rows are kept (a LIMIT pushed into the sort).
class OrderByOp final : public Operator {
 public:
  OrderByOp(OperatorPtr input, std::vector<SortKey> keys, std::optional<std::uint64_t> topK,
            std::string text);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override { input_->close(); }
  void explain(std::string& out, int depth) const override;

 private:
  OperatorPtr input_;
  std::vector<SortKey> keys_;
  std::optional<std::uint64_t> topK_;
  std::string text_;
  Batch rows_;
  std::vector<std::uint32_t> order_;
  std::size_t pos_ = 0;
};

struct AggregatePlan {
  std::string name;  // COUNT SUM MIN MAX AVG SAMPLE GROUP_CONCAT
  enum class Kind { Count, Sum, Avg, Min, Max, Sample, GroupConcat } kind = Kind::Count;
  bool distinct = false, star = false;
  std::string separator = " ";
  std::optional<CompiledExpr> arg;
  int slot = -1;
};

struct GroupKeyPlan {
  CompiledExpr expr;
  int slot = -1;  // where the key value goes (-1: nowhere)
};

/// GROUP BY with aggregates (Group + Aggregation + AggregateJoin).
class GroupOp final : public Operator {
 public:
  GroupOp(OperatorPtr input, std::vector<GroupKeyPlan> keys, std::vector<AggregatePlan> aggs,
          std::string text);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void close() override { input_->close(); }
  void explain(std::string& out, int depth) const override;

 private:
  OperatorPtr input_;
  std::vector<GroupKeyPlan> keys_;
  std::vector<AggregatePlan> aggs_;
  std::string text_;
  Batch results_;
  std::size_t pos_ = 0;
};

/// A property path between two ends (constants or variables).
class PathOp final : public Operator {
 public:
  PathOp(ScanTerm s, query::Path path, ScanTerm o, GraphSpec graph, std::string text);
  void open(ExecContext& ctx, const TermId* seed) override;
  /// The rows of the last open.
  std::size_t rows() const { return results_.rows(); }
  bool next(Batch& out) override;
  void explain(std::string& out, int depth) const override;

 private:
  ScanTerm s_, o_;
  query::Path path_;
  GraphSpec graph_;
  std::string text_;
  Batch results_;
  std::size_t pos_ = 0;
};

/// GRAPH ?g over a pattern that is not a BGP: the pattern evaluated in each named graph.
/// `inner` is built per graph by `make` (its patterns then match that graph).
class GraphIterOp final : public Operator {
 public:
  using Factory = std::function<OperatorPtr(const GraphSpec&)>;
  GraphIterOp(int slot, std::shared_ptr<const std::vector<TermId>> allowed, Factory make,
              OperatorPtr sample);
  void open(ExecContext& ctx, const TermId* seed) override;
  bool next(Batch& out) override;
  void explain(std::string& out, int depth) const override;

 private:
  int slot_;
  std::shared_ptr<const std::vector<TermId>> allowed_;
  Factory make_;
  OperatorPtr sample_;
  Batch results_;
  std::size_t pos_ = 0;
};

/// Indentation helper for explain().
void indent(std::string& out, int depth);
/// One EXPLAIN line: indented text followed by the operator's row estimate.
void line(std::string& out, int depth, const std::string& text, double estimate);

}  // namespace rkg::query::eval::detail
