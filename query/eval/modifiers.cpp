// SPDX-License-Identifier: MIT
// Unary operators: filter, extend, project, distinct/reduced, slice, order by, group by.
#include <algorithm>
#include <set>
#include <unordered_set>

#include "query/eval/detail/operators.h"
#include "query/expr/aggregate.h"

namespace rkg::query::eval::detail {
// ---- Filter ----

FilterOp::FilterOp(OperatorPtr input, std::vector<CompiledExpr> exprs, std::string text)
    : input_(std::move(input)), exprs_(std::move(exprs)), text_(std::move(text)) {}

void FilterOp::open(ExecContext& ctx, const TermId* seed) {
  ctx_ = &ctx;
  in_ = Batch(width);
  input_->open(ctx, seed);
}

bool FilterOp::next(Batch& out) {
  out.clear();
  while (out.empty()) {
    if (!input_->next(in_)) return false;
    for (std::size_t i = 0; i < in_.rows(); ++i) {
      const TermId* r = in_.row(i);
      bool ok = true;
      for (const auto& e : exprs_)
        if (evalBool(e, r, *ctx_) != expr::Tri::True) {
          ok = false;
          break;
        }
      if (ok) out.push(r);
    }
  }
  return true;
}

namespace {

// The plans of the EXISTS patterns inside an expression, one block each.
void explainExists(const CompiledExpr& e, std::string& out, int depth) {
  if (e.exists) {
    indent(out, depth);
    out += "Exists\n";
    e.exists->explain(out, depth + 1);
  }
  for (const auto& a : e.args) explainExists(a, out, depth);
}

}  // namespace

void FilterOp::explain(std::string& out, int depth) const {
  line(out, depth, "Filter " + text_, estimate);
  for (const auto& e : exprs_) explainExists(e, out, depth + 1);
  input_->explain(out, depth + 1);
}

// ---- Extend ----

ExtendOp::ExtendOp(OperatorPtr input, std::vector<Assignment> assignments)
    : input_(std::move(input)), assignments_(std::move(assignments)) {}

void ExtendOp::open(ExecContext& ctx, const TermId* seed) {
  ctx_ = &ctx;
  input_->open(ctx, seed);
}

bool ExtendOp::next(Batch& out) {
  do {
    if (!input_->next(out)) return false;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < out.rows(); ++i) {
      TermId* r = out.row(i);
      ctx_->functions().beginSolution();
      bool compatible = true;
      for (const auto& a : assignments_) {
        auto v = evalId(a.expr, r, *ctx_);
        if (r[a.slot] == 0)
          r[a.slot] = v ? *v : 0;
        else if (seedSafe && v && *v != r[a.slot])
          compatible = false;  // probed by a bind join: the seed's binding differs
      }
      if (!compatible) continue;
      if (kept != i) std::copy(r, r + out.width(), out.row(kept));
      ++kept;
    }
    while (out.rows() > kept) out.popRow();
  } while (out.empty());
  return true;
}

void ExtendOp::explain(std::string& out, int depth) const {
  std::string t = "Extend";
  for (const auto& a : assignments_) t += " #" + std::to_string(a.slot) + ":=" + a.text;
  line(out, depth, t, estimate);
  input_->explain(out, depth + 1);
}

// ---- Project ----

ProjectOp::ProjectOp(OperatorPtr input, std::vector<int> slots, std::string text)
    : input_(std::move(input)), slots_(std::move(slots)), text_(std::move(text)) {}

void ProjectOp::open(ExecContext& ctx, const TermId* seed) {
  keep_.assign(width, false);
  for (int s : slots_) keep_[static_cast<std::size_t>(s)] = true;
  std::vector<TermId> inner(width, 0);
  for (int s : slots_) inner[static_cast<std::size_t>(s)] = seed[s];
  input_->open(ctx, inner.data());
}

bool ProjectOp::next(Batch& out) {
  if (!input_->next(out)) return false;
  for (std::size_t i = 0; i < out.rows(); ++i) {
    TermId* r = out.row(i);
    for (std::size_t k = 0; k < width; ++k)
      if (!keep_[k]) r[k] = 0;
  }
  return true;
}

void ProjectOp::explain(std::string& out, int depth) const {
  line(out, depth, "Project " + text_, estimate);
  input_->explain(out, depth + 1);
}

// ---- Distinct ----

std::size_t DistinctOp::Hash::operator()(const std::vector<TermId>& v) const {
  std::uint64_t h = 1469598103934665603ull;
  for (TermId x : v) h = (h ^ x) * 1099511628211ull;
  return static_cast<std::size_t>(h);
}

DistinctOp::DistinctOp(OperatorPtr input, bool reduced)
    : input_(std::move(input)), reduced_(reduced) {}

void DistinctOp::open(ExecContext& ctx, const TermId* seed) {
  seen_.clear();
  in_ = Batch(width);
  input_->open(ctx, seed);
}

bool DistinctOp::next(Batch& out) {
  out.clear();
  std::vector<TermId> key(width);
  while (out.empty()) {
    if (!input_->next(in_)) return false;
    for (std::size_t i = 0; i < in_.rows(); ++i) {
      key.assign(in_.row(i), in_.row(i) + width);
      if (seen_.emplace(key, 0).second) out.push(in_.row(i));
    }
  }
  return true;
}

void DistinctOp::close() {
  input_->close();
  seen_.clear();
}

void DistinctOp::explain(std::string& out, int depth) const {
  line(out, depth, reduced_ ? "Reduced" : "Distinct", estimate);
  input_->explain(out, depth + 1);
}

// ---- Slice ----

SliceOp::SliceOp(OperatorPtr input, std::uint64_t offset, std::optional<std::uint64_t> limit)
    : input_(std::move(input)), offset_(offset), limit_(limit) {}

void SliceOp::open(ExecContext& ctx, const TermId* seed) {
  skipped_ = emitted_ = 0;
  in_ = Batch(width);
  if (limit_ && *limit_ == 0) return;
  input_->open(ctx, seed);
}

bool SliceOp::next(Batch& out) {
  out.clear();
  while (out.empty()) {
    if (limit_ && emitted_ >= *limit_) return false;
    if (!input_->next(in_)) return false;
    for (std::size_t i = 0; i < in_.rows(); ++i) {
      if (skipped_ < offset_) {
        ++skipped_;
        continue;
      }
      if (limit_ && emitted_ >= *limit_) break;
      out.push(in_.row(i));
      ++emitted_;
    }
  }
  return true;
}

void SliceOp::explain(std::string& out, int depth) const {
  line(out, depth,
       "Slice offset=" + std::to_string(offset_) +
           (limit_ ? " limit=" + std::to_string(*limit_) : std::string()),
       estimate);
  input_->explain(out, depth + 1);
}

// ---- OrderBy ----

OrderByOp::OrderByOp(OperatorPtr input, std::vector<SortKey> keys,
                     std::optional<std::uint64_t> topK, std::string text)
    : input_(std::move(input)), keys_(std::move(keys)), topK_(topK), text_(std::move(text)) {}

void OrderByOp::open(ExecContext& ctx, const TermId* seed) {
  rows_ = Batch(width);
  Batch b(width);
  input_->open(ctx, seed);
  while (input_->next(b)) {
    rows_.append(b);
    ctx.check();
  }
  input_->close();
  const std::size_t n = rows_.rows(), nk = keys_.size();
  // Sort keys evaluated once per row (variables are read in place).
  std::vector<TermId> keyIds(n * nk);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < nk; ++k) {
      auto v = evalId(keys_[k].expr, rows_.row(i), ctx);
      keyIds[i * nk + k] = v ? *v : 0;
    }
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) order_[i] = static_cast<std::uint32_t>(i);
  auto less = [&](std::uint32_t a, std::uint32_t b) {
    for (std::size_t k = 0; k < nk; ++k) {
      int c = compareIds(ctx, keyIds[a * nk + k], keyIds[b * nk + k]);
      if (c != 0) return keys_[k].descending ? c > 0 : c < 0;
    }
    return a < b;
  };
  if (topK_ && *topK_ < n) {
    std::partial_sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(*topK_),
                      order_.end(), less);
    order_.resize(*topK_);
  } else {
    std::sort(order_.begin(), order_.end(), less);
  }
  pos_ = 0;
}

bool OrderByOp::next(Batch& out) {
  out.clear();
  while (pos_ < order_.size() && !out.full()) out.push(rows_.row(order_[pos_++]));
  return !out.empty();
}

void OrderByOp::explain(std::string& out, int depth) const {
  line(out, depth, "OrderBy " + text_ + (topK_ ? " top=" + std::to_string(*topK_) : std::string()),
       estimate);
  input_->explain(out, depth + 1);
}

// ---- Group ----

namespace {

struct VecHash {
  std::size_t operator()(const std::vector<TermId>& v) const {
    std::uint64_t h = 1469598103934665603ull;
    for (TermId x : v) h = (h ^ x) * 1099511628211ull;
    return static_cast<std::size_t>(h);
  }
};

/// The running state of one aggregate in one group.
struct AggState {
  std::int64_t count = 0;
  bool error = false;
  TermId best = 0;  // MIN / MAX / SAMPLE
  std::optional<expr::SumAccumulator> sum;
  std::optional<expr::AvgAccumulator> avg;
  std::optional<expr::GroupConcatAccumulator> concat;
  std::unordered_set<TermId> seen;                            // DISTINCT
  std::unordered_set<std::vector<TermId>, VecHash> seenRows;  // COUNT(DISTINCT *)
};

}  // namespace

GroupOp::GroupOp(OperatorPtr input, std::vector<GroupKeyPlan> keys, std::vector<AggregatePlan> aggs,
                 std::string text)
    : input_(std::move(input)),
      keys_(std::move(keys)),
      aggs_(std::move(aggs)),
      text_(std::move(text)) {
  using K = AggregatePlan::Kind;
  for (auto& a : aggs_) {
    a.kind = a.name == "SUM"            ? K::Sum
             : a.name == "AVG"          ? K::Avg
             : a.name == "MIN"          ? K::Min
             : a.name == "MAX"          ? K::Max
             : a.name == "SAMPLE"       ? K::Sample
             : a.name == "GROUP_CONCAT" ? K::GroupConcat
                                        : K::Count;
  }
}

void GroupOp::open(ExecContext& ctx, const TermId* seed) {
  using K = AggregatePlan::Kind;
  results_ = Batch(width);
  pos_ = 0;
  std::unordered_map<std::vector<TermId>, std::size_t, VecHash> index;
  IdIndex index1;  // the common case: one group key
  std::vector<std::vector<TermId>> groupKeys;
  std::vector<std::vector<AggState>> states;
  auto newState = [&] {
    std::vector<AggState> s(aggs_.size());
    for (std::size_t a = 0; a < aggs_.size(); ++a) {
      const auto& ag = aggs_[a];
      if (ag.kind == K::Sum) s[a].sum.emplace();
      if (ag.kind == K::Avg) s[a].avg.emplace();
      if (ag.kind == K::GroupConcat) s[a].concat.emplace(ag.separator);
    }
    return s;
  };
  if (keys_.empty()) {
    groupKeys.emplace_back();
    states.push_back(newState());
  }
  // Plain variables (keys and aggregate arguments) are read from their slots.
  auto value = [&](const CompiledExpr& e, const TermId* r) -> TermId {
    if (e.kind == ExprKind::Variable) return r[e.slot];
    auto v = evalId(e, r, ctx);
    return v ? *v : 0;
  };
  Batch b(width);
  std::vector<TermId> key(keys_.size());
  // One variable key and plain COUNTs (a histogram): counted on ids in a tight loop.
  bool countsOnly = keys_.size() == 1 && keys_[0].expr.kind == ExprKind::Variable;
  std::vector<int> countSlots;  // -1: COUNT(*)
  for (const auto& ag : aggs_) {
    countsOnly &= ag.kind == K::Count && !ag.distinct &&
                  (ag.star || (ag.arg && ag.arg->kind == ExprKind::Variable));
    countSlots.push_back(ag.star || !ag.arg ? -1 : ag.arg->slot);
  }
  input_->open(ctx, seed);
  while (countsOnly && input_->next(b)) {
    const int keySlot = keys_[0].expr.slot;
    for (std::size_t i = 0; i < b.rows(); ++i) {
      const TermId* r = b.row(i);
      ctx.check();
      bool fresh;
      const std::size_t group =
          index1.findOrAdd(r[keySlot], static_cast<std::uint32_t>(groupKeys.size()), fresh);
      if (fresh) {
        groupKeys.push_back({r[keySlot]});
        states.push_back(newState());
      }
      AggState* st = states[group].data();
      for (std::size_t a = 0; a < countSlots.size(); ++a)
        st[a].count += countSlots[a] < 0 || r[countSlots[a]] != 0;
    }
  }
  while (!countsOnly && input_->next(b)) {
    for (std::size_t i = 0; i < b.rows(); ++i) {
      const TermId* r = b.row(i);
      ctx.check();
      std::size_t group = 0;
      if (keys_.size() == 1) {
        TermId k = value(keys_[0].expr, r);
        bool fresh;
        group = index1.findOrAdd(k, static_cast<std::uint32_t>(groupKeys.size()), fresh);
        if (fresh) {
          groupKeys.push_back({k});
          states.push_back(newState());
        }
      } else if (!keys_.empty()) {
        for (std::size_t k = 0; k < keys_.size(); ++k) key[k] = value(keys_[k].expr, r);
        auto it = index.find(key);
        if (it == index.end()) {
          it = index.emplace(key, groupKeys.size()).first;
          groupKeys.push_back(key);
          states.push_back(newState());
        }
        group = it->second;
      }
      auto& st = states[group];
      for (std::size_t a = 0; a < aggs_.size(); ++a) {
        const auto& ag = aggs_[a];
        AggState& s = st[a];
        if (ag.star) {
          if (ag.distinct) {
            s.seenRows.emplace(r, r + width);
            s.count = static_cast<std::int64_t>(s.seenRows.size());
          } else {
            ++s.count;
          }
          continue;
        }
        const TermId v = value(*ag.arg, r);
        if (!v) {
          if (ag.kind != K::Count && ag.kind != K::Sample) s.error = true;
          continue;
        }
        if (ag.distinct && !s.seen.insert(v).second) continue;
        switch (ag.kind) {
          case K::Count:
            ++s.count;
            break;
          case K::Sample:
            if (!s.best) s.best = v;
            break;
          case K::Min:
          case K::Max:
            if (!s.best) {
              s.best = v;
            } else {
              int c = compareIds(ctx, v, s.best);
              if (ag.kind == K::Min ? c < 0 : c > 0) s.best = v;
            }
            break;
          case K::Sum:
            s.sum->add(ctx.term(v).view());
            break;
          case K::Avg:
            s.avg->add(ctx.term(v).view());
            break;
          case K::GroupConcat:
            s.concat->add(ctx.term(v).view());
            break;
        }
      }
    }
  }
  input_->close();
  std::vector<TermId> out(width, 0);
  results_.reserve(groupKeys.size());
  for (std::size_t g = 0; g < groupKeys.size(); ++g) {
    std::fill(out.begin(), out.end(), 0);
    for (std::size_t k = 0; k < keys_.size(); ++k)
      if (keys_[k].slot >= 0) out[static_cast<std::size_t>(keys_[k].slot)] = groupKeys[g][k];
    for (std::size_t a = 0; a < aggs_.size(); ++a) {
      const auto& ag = aggs_[a];
      AggState& s = states[g][a];
      std::optional<Term> t;
      TermId id = 0;
      if (ag.kind == K::Count) {
        id = *storage::inlineId(expr::integerTerm(s.count).view());
      } else if (s.error) {
        id = 0;
      } else if (ag.kind == K::Sample || ag.kind == K::Min || ag.kind == K::Max) {
        id = s.best;
      } else if (ag.kind == K::Sum) {
        t = s.sum->result();
      } else if (ag.kind == K::Avg) {
        t = s.avg->result();
      } else if (ag.kind == K::GroupConcat) {
        // §18.5.1.7: the result is a simple literal (the W3C tests expect no language tag
        // even when every element shares one), so drop the tag rkg_query_expr keeps.
        t = s.concat->result();
        if (t && !t->lang.empty()) t = Term::literal(t->value);
      }
      if (t) id = ctx.intern(*t);
      out[static_cast<std::size_t>(ag.slot)] = id;
    }
    results_.push(out.data());
  }
}

bool GroupOp::next(Batch& out) {
  out.clear();
  while (pos_ < results_.rows() && !out.full()) out.push(results_.row(pos_++));
  return !out.empty();
}

void GroupOp::explain(std::string& out, int depth) const {
  line(out, depth, "Group " + text_, estimate);
  input_->explain(out, depth + 1);
}

}  // namespace rkg::query::eval::detail
