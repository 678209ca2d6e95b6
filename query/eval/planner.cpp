// SPDX-License-Identifier: MIT
// The physical planner: algebra -> operators. Chooses bind joins where the right side can be
// probed with bound ids, hash joins otherwise, pushes range filters into scans, orders BGPs
// by the bindings that flow in, and turns ORDER BY + LIMIT into a top-k sort.
#include <algorithm>
#include <cmath>
#include <functional>

#include "query/eval/detail/operators.h"
#include "query/eval/eval.h"
#include "query/eval/service.h"
#include "query/expr/value.h"

namespace rkg::query::eval {

using namespace algebra;
using detail::GraphSpec;
using detail::ScanTerm;
using detail::TriplePlan;

// ---------------------------------------------------------------- VariableTable

int VariableTable::slot(const std::string& name) {
  auto it = slots_.find(name);
  if (it != slots_.end()) return it->second;
  int s = static_cast<int>(names_.size());
  slots_.emplace(name, s);
  names_.push_back(name);
  return s;
}

int VariableTable::find(const std::string& name) const {
  auto it = slots_.find(name);
  return it == slots_.end() ? -1 : it->second;
}

// ---------------------------------------------------------------- estimator

std::size_t CountCache::KeyHash::operator()(const Key& k) const {
  std::uint64_t h = 0x9e3779b97f4a7c15ull;
  for (std::uint64_t x : k) h = (h ^ x) * 0xff51afd7ed558ccdull;
  return static_cast<std::size_t>(h ^ (h >> 29));
}

std::uint64_t CountCache::count(const storage::Snapshot& snap, const storage::QuadPattern& pat,
                                std::uint64_t cap) {
  const std::uint64_t flags = (pat.s ? 1u : 0u) | (pat.p ? 2u : 0u) | (pat.o ? 4u : 0u) |
                              (pat.g ? 8u : 0u) | (pat.namedGraphsOnly ? 16u : 0u) |
                              (pat.objectRange ? 32u : 0u);
  Key k{flags,
        pat.s.value_or(0),
        pat.p.value_or(0),
        pat.o.value_or(0),
        pat.g.value_or(0),
        pat.objectRange ? pat.objectRange->first : 0,
        pat.objectRange ? pat.objectRange->second : 0,
        cap};
  {
    std::lock_guard lock(mutex_);
    auto it = counts_.find(k);
    if (it != counts_.end()) return it->second;
  }
  std::uint64_t n = snap.count(pat, cap);
  std::lock_guard lock(mutex_);
  if (counts_.size() > 100000) counts_.clear();
  counts_.emplace(k, n);
  return n;
}

void CountCache::clear() {
  std::lock_guard lock(mutex_);
  counts_.clear();
}

StoreEstimator::StoreEstimator(ExecContext& ctx, const storage::StoreStats* stats,
                               CountCache* counts)
    : ctx_(ctx), stats_(stats), counts_(counts) {}

std::uint64_t StoreEstimator::count(const storage::QuadPattern& pattern, std::uint64_t cap) const {
  return counts_ ? counts_->count(ctx_.snapshot(), pattern, cap)
                 : ctx_.snapshot().count(pattern, cap);
}

const storage::StoreStats::Predicate* StoreEstimator::predicate(storage::TermId p) const {
  if (!stats_) return nullptr;
  if (byPredicate_.empty() && !stats_->predicates.empty()) {
    // Sorted once per query, on the first look-up (small queries make a few).
    byPredicate_.reserve(stats_->predicates.size());
    for (const auto& s : stats_->predicates) byPredicate_.push_back({s.p, &s});
    std::sort(byPredicate_.begin(), byPredicate_.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  auto it = std::lower_bound(byPredicate_.begin(), byPredicate_.end(), p,
                             [](const auto& e, storage::TermId v) { return e.first < v; });
  return it != byPredicate_.end() && it->first == p ? it->second : nullptr;
}

double StoreEstimator::triple(const Triple& t, const std::set<std::string>& bound) const {
  storage::QuadPattern pat;
  MemoKey key{};  // per position: 0 and the constant's id, or 1 (bound variable) / 2 (free)
  std::optional<storage::TermId>* spo[3] = {&pat.s, &pat.p, &pat.o};
  int k = 0;
  for (const Node* n : {&t.s, &t.p, &t.o}) {
    std::optional<storage::TermId>& pos = *spo[k];
    if (n->isVar()) {
      key[2 * k] = bound.count(n->value) ? 1 : 2;
      ++k;
      continue;
    }
    pos = ctx_.find(n->termView());
    if (!pos) return 0;
    key[2 * k + 1] = *pos;
    ++k;
  }
  auto it = memo_.find(key);
  if (it != memo_.end()) return it->second;
  const double total = stats_ && stats_->quads ? static_cast<double>(stats_->quads) : 1e6;
  const storage::StoreStats::Predicate* ps = pat.p ? predicate(*pat.p) : nullptr;
  double c;
  constexpr std::uint64_t kCap = 10000;  // cached across queries with the statistics
  if (pat.s || pat.o) {
    std::uint64_t n = count(pat, kCap);
    if (n < kCap) {
      c = static_cast<double>(n);
    } else if (ps) {
      c = static_cast<double>(ps->quads) /
          static_cast<double>(std::max<std::uint64_t>(1, pat.s ? ps->subjects : ps->objects));
      c = std::max(c, static_cast<double>(kCap));
    } else {
      c = std::max(total / 100, static_cast<double>(kCap));
    }
  } else if (pat.p) {
    c = ps ? static_cast<double>(ps->quads) : static_cast<double>(count(pat, 100000));
  } else {
    c = total;
  }
  auto boundVar = [&](const Node& n) { return n.isVar() && bound.count(n.value); };
  if (boundVar(t.s))
    c /= ps ? static_cast<double>(std::max<std::uint64_t>(1, ps->subjects))
            : std::max(1.0, total / 10);
  if (boundVar(t.o))
    c /= ps ? static_cast<double>(std::max<std::uint64_t>(1, ps->objects))
            : std::max(1.0, total / 10);
  if (boundVar(t.p))
    c /= stats_ ? std::max<double>(1, static_cast<double>(stats_->predicates.size())) : 10;
  // A scan costs at least one probe; ties go to the more bound pattern.
  int free = 0;
  for (const Node* n : {&t.s, &t.p, &t.o}) free += n->isVar() && !bound.count(n->value);
  c = std::max(c, 0.0) + 0.01 * free;
  memo_.emplace(key, c);
  return c;
}

// ---------------------------------------------------------------- planner

namespace {

void varsOfExpr(const Expr& e, VariableTable& vars);

void varsOf(const Op& op, VariableTable& vars) {
  auto node = [&](const Node& n) {
    if (n.isVar()) vars.slot(n.value);
  };
  std::visit(
      [&](const auto& n) {
        using T = std::decay_t<decltype(n)>;
        if constexpr (std::is_same_v<T, Bgp>) {
          for (const auto& t : n.triples) {
            node(t.s);
            node(t.p);
            node(t.o);
          }
        } else if constexpr (std::is_same_v<T, PathPattern>) {
          node(n.s);
          node(n.o);
        } else if constexpr (std::is_same_v<T, Graph>) {
          node(n.name);
        } else if constexpr (std::is_same_v<T, Service>) {
          node(n.endpoint);
        } else if constexpr (std::is_same_v<T, Values>) {
          for (const auto& v : n.vars) vars.slot(v);
        } else if constexpr (std::is_same_v<T, Extend>) {
          vars.slot(n.var);
          varsOfExpr(n.expr, vars);
        } else if constexpr (std::is_same_v<T, Filter>) {
          for (const auto& e : n.exprs) varsOfExpr(e, vars);
        } else if constexpr (std::is_same_v<T, LeftJoin>) {
          for (const auto& e : n.filter) varsOfExpr(e, vars);
        } else if constexpr (std::is_same_v<T, Group>) {
          for (const auto& k : n.keys) {
            varsOfExpr(k.expr, vars);
            if (!k.var.empty()) vars.slot(k.var);
          }
          for (const auto& a : n.aggregates) {
            vars.slot(a.var);
            varsOfExpr(a.aggregate, vars);
          }
        } else if constexpr (std::is_same_v<T, OrderBy>) {
          for (const auto& k : n.keys) varsOfExpr(k.expr, vars);
        } else if constexpr (std::is_same_v<T, Project>) {
          for (const auto& v : n.vars) vars.slot(v);
        }
        if constexpr (requires { n.left; }) {
          varsOf(*n.left, vars);
          varsOf(*n.right, vars);
        } else if constexpr (requires { n.input; }) {
          varsOf(*n.input, vars);
        }
      },
      op.v);
}

void varsOfExpr(const Expr& e, VariableTable& vars) {
  if (e.kind == ExprKind::Variable) vars.slot(e.node.value);
  for (const auto& a : e.args) varsOfExpr(a, vars);
  if (e.pattern) varsOf(*e.pattern, vars);
}

std::string sseList(const std::vector<Expr>& es) {
  std::string s;
  for (const auto& e : es) s += (s.empty() ? "" : " ") + toSse(e);
  return s;
}

// A FILTER conjunct `?v op constant` (or reversed) with an inline-able numeric/dateTime
// constant: the id range of the inline values it admits.
struct RangeBound {
  std::string var;
  std::optional<std::pair<storage::TermId, storage::TermId>> range;
};

std::optional<RangeBound> rangeOf(const Expr& e) {
  if (e.args.size() != 2) return std::nullopt;
  ExprKind k = e.kind;
  const Expr* v = &e.args[0];
  const Expr* c = &e.args[1];
  if (v->kind != ExprKind::Variable) {
    std::swap(v, c);
    switch (k) {
      case ExprKind::Less:
        k = ExprKind::Greater;
        break;
      case ExprKind::Greater:
        k = ExprKind::Less;
        break;
      case ExprKind::LessEqual:
        k = ExprKind::GreaterEqual;
        break;
      case ExprKind::GreaterEqual:
        k = ExprKind::LessEqual;
        break;
      default:
        break;
    }
  }
  if (v->kind != ExprKind::Variable || c->kind != ExprKind::Constant || !c->node.isLiteral())
    return std::nullopt;
  if (k != ExprKind::Less && k != ExprKind::Greater && k != ExprKind::LessEqual &&
      k != ExprKind::GreaterEqual && k != ExprKind::Equal)
    return std::nullopt;
  expr::Value val = expr::readValue(c->node.termView());
  const std::int64_t kMin = std::numeric_limits<std::int64_t>::min() / 64;
  const std::int64_t kMax = std::numeric_limits<std::int64_t>::max() / 64;
  if (val.kind == expr::ValueKind::Numeric && val.num == expr::NumType::Integer &&
      c->node.datatype == storage::vocab::kXsdInteger) {
    auto id = storage::inlineId(c->node.termView());
    if (!id) return std::nullopt;
    std::int64_t x = storage::inlineInteger(*id);
    std::int64_t lo = kMin, hi = kMax;
    if (k == ExprKind::Less) hi = x - 1;
    if (k == ExprKind::LessEqual) hi = x;
    if (k == ExprKind::Greater) lo = x + 1;
    if (k == ExprKind::GreaterEqual) lo = x;
    if (k == ExprKind::Equal) lo = hi = x;
    return RangeBound{v->node.value, storage::integerIdRange(lo, hi)};
  }
  if (val.kind == expr::ValueKind::Temporal && val.type == expr::XsdType::DateTime) {
    auto id = storage::inlineId(c->node.termView());
    if (!id) return std::nullopt;  // a constant with a time zone offset: no pushdown
    std::int64_t x = storage::inlineDateTimeMillis(*id);
    std::int64_t lo = kMin / 4, hi = kMax / 4;
    if (k == ExprKind::Less) hi = x - 1;
    if (k == ExprKind::LessEqual) hi = x;
    if (k == ExprKind::Greater) lo = x + 1;
    if (k == ExprKind::GreaterEqual) lo = x;
    if (k == ExprKind::Equal) lo = hi = x;
    return RangeBound{v->node.value, storage::dateTimeIdRange(lo, hi)};
  }
  return std::nullopt;
}

// Index probes cost about this many sequentially scanned quads (measured on the benchmark
// history: a seek is a few thousand instructions, a scanned quad several hundred).
constexpr double kProbeCost = 3.0;
// A probe of the store's in-memory arrays (a galloping search) costs about as much as
// reading one quad from them into a hash table.
constexpr double kMemoryProbeCost = 1.0;

// Dictionary ids (sequence << 3 | tag) lie in (0, 2^44); inline values there are skipped.
constexpr storage::TermId kDictionaryIdLimit = storage::TermId{1} << 44;

class Planner : public std::enable_shared_from_this<Planner> {
 public:
  Planner(ExecContext& ctx, VariableTable& vars, const storage::StoreStats* stats,
          const StoreEstimator* shared)
      : ctx_(ctx),
        vars_(vars),
        own_(shared ? nullptr : std::make_unique<StoreEstimator>(ctx, stats)),
        est_(shared ? *shared : *own_) {}

  GraphSpec defaultGraph() const {
    const Dataset& ds = ctx_.dataset();
    GraphSpec g;
    if (ds.defaultGraphs) {
      g.kind = GraphSpec::Kind::Set;
      g.set = std::make_shared<std::vector<storage::TermId>>(*ds.defaultGraphs);
    } else {
      g.kind = ds.unionDefault ? GraphSpec::Kind::Union : GraphSpec::Kind::Store;
    }
    return g;
  }

  std::shared_ptr<const std::vector<storage::TermId>> namedSet() const {
    if (!ctx_.dataset().namedGraphs) return nullptr;
    return std::make_shared<std::vector<storage::TermId>>(*ctx_.dataset().namedGraphs);
  }

  OperatorPtr plan(const Op& op, const GraphSpec& g, const std::set<std::string>& bound) {
    ctx_.check();
    OperatorPtr out = std::visit([&](const auto& n) { return planNode(n, op, g, bound); }, op.v);
    out->width = vars_.size();
    return out;
  }

 private:
  std::vector<int> slotsOf(const std::set<std::string>& names) {
    std::vector<int> s;
    for (const auto& n : names)
      if (int k = vars_.find(n); k >= 0) s.push_back(k);
    return s;
  }

  // Whether every expression reads only variables in `known` and holds no EXISTS (whose
  // pattern would see a seed's other bindings): then a seed changes none of their values.
  static bool closedOver(const std::vector<Expr>& exprs, const std::set<std::string>& known) {
    std::function<bool(const Expr&)> noExists = [&](const Expr& e) {
      if (e.kind == ExprKind::Exists || e.kind == ExprKind::NotExists) return false;
      for (const auto& a : e.args)
        if (!noExists(a)) return false;
      return true;
    };
    for (const auto& e : exprs) {
      if (!noExists(e)) return false;
      for (const auto& v : opt::expressionVariables(e))
        if (!known.count(v)) return false;
    }
    return true;
  }
  static bool closedOver(const std::vector<Expr>& exprs, const Op& input) {
    return closedOver(exprs, opt::certainVariables(input));
  }

  void annotate(Operator& o, const Op& op, double estimate) {
    o.estimate = estimate;
    o.certain = slotsOf(opt::certainVariables(op));
    o.width = vars_.size();
  }

  ScanTerm scanTerm(const Node& n, bool internMissing = false) {
    ScanTerm t;
    if (n.isVar()) {
      t.isVar = true;
      t.slot = vars_.slot(n.value);
      return t;
    }
    if (internMissing) {
      t.id = ctx_.intern(n.term());
    } else {
      auto id = ctx_.find(n.termView());
      t.id = id ? *id : 0;
    }
    return t;
  }

  // `bound`: the variables every row the expression sees binds; an EXISTS pattern is opened
  // with such a row as its seed, so it is planned (its triples ordered) with them bound.
  CompiledExpr compile(const Expr& e, const GraphSpec& g, const std::set<std::string>& bound = {}) {
    CompiledExpr c;
    c.kind = e.kind;
    c.name = e.name;
    if (e.kind == ExprKind::Variable) c.slot = vars_.slot(e.node.value);
    if (e.kind == ExprKind::Constant) {
      c.constTerm = e.node.term();
      auto id = ctx_.find(c.constTerm);
      c.constId = id ? *id : 0;
    }
    if (e.kind == ExprKind::Builtin) c.builtin = expr::lookupBuiltin(e.name);
    if (e.kind == ExprKind::Function) c.function = expr::FunctionRegistry::global().find(e.name);
    for (const auto& a : e.args) c.args.push_back(compile(a, g, bound));
    if ((e.kind == ExprKind::Exists || e.kind == ExprKind::NotExists) && e.pattern)
      c.exists = std::shared_ptr<Operator>(plan(*e.pattern, g, bound).release());
    return c;
  }

  // ---- node planners ----

  OperatorPtr planNode(const Bgp& b, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    return planBgp(b, op, g, bound, {});
  }

  OperatorPtr planBgp(const Bgp& b, const Op& op, const GraphSpec& g,
                      const std::set<std::string>& bound, const std::vector<RangeBound>& ranges) {
    if (b.triples.empty()) {
      if (g.kind == GraphSpec::Kind::Nothing) return std::make_unique<detail::EmptyOp>("no graph");
      auto s = std::make_unique<detail::SingletonOp>();
      s->seedSafe = true;
      annotate(*s, op, 1);
      return s;
    }
    // With range filters, a triple whose object the range restricts is ordered by the range's
    // count: a selective range (the last second of a long history) comes first.
    struct RangeAware final : opt::Estimator {
      Planner& p;
      const std::vector<RangeBound>& r;
      RangeAware(Planner& planner, const std::vector<RangeBound>& ranges) : p(planner), r(ranges) {}
      double triple(const Triple& t, const std::set<std::string>& bound) const override {
        return p.rangeEstimate(t, bound, r);
      }
    };
    std::vector<Triple> ordered =
        ranges.empty() ? opt::orderTriples(b.triples, bound, est_)
                       : opt::orderTriples(b.triples, bound, RangeAware(*this, ranges));
    const double opens = outerRows_;
    outerRows_ = 1;
    // Walk the order; a triple whose probes (rows so far times opens of this BGP) cost more
    // than reading it once into a hash table becomes the build side of a hash join.
    OperatorPtr chain;
    std::vector<Triple> pending;
    std::set<std::string> seen = bound, chainVars = bound;
    double rows = 1, chainEst = 1;
    auto flush = [&]() -> bool {
      if (pending.empty()) return true;
      OperatorPtr scan = scanOf(pending, op, g, chainVars, ranges);
      if (!scan) return false;
      for (const auto& t : pending)
        for (const Node* n : {&t.s, &t.p, &t.o})
          if (n->isVar()) chainVars.insert(n->value);
      pending.clear();
      chainEst = chainEst * std::max(1.0, scan->estimate);
      if (!chain) {
        chain = std::move(scan);
      } else {
        chain = std::make_unique<detail::BindJoinOp>(std::move(chain), std::move(scan));
        annotate(*chain, op, chainEst);
      }
      return true;
    };
    for (const auto& t : ordered) {
      const double e = std::max(rangeEstimate(t, seen, ranges), 0.001);
      bool shares = false;
      std::set<std::string> tv;
      for (const Node* n : {&t.s, &t.p, &t.o})
        if (n->isVar()) {
          tv.insert(n->value);
          shares |= seen.count(n->value) > 0;
        }
      const double standalone = est_.triple(t, bound);
      bool ranged = false;
      for (const auto& r : ranges) ranged |= t.o.isVar() && r.var == t.o.value;
      // An index probe (a B-tree descent plus a statement reset) costs several sequential
      // steps, so reading the triple once wins well before it is smaller than the probes.
      if ((!pending.empty() || chain) && shares && !ranged && rows * opens >= 5000 &&
          standalone < probeCost(t, seen, g) * rows * opens) {
        // Both read once anyway: when the two come in the same order, merge them.
        if (!chain && pending.size() == 1 && opens <= 1) {
          if (OperatorPtr m = mergeJoin(pending[0], t, op, g, bound, ranges, rows * e)) {
            chain = std::move(m);
            chainEst = chain->estimate;
            for (const Triple* x : {static_cast<const Triple*>(&pending[0]), &t})
              for (const Node* n : {&x->s, &x->p, &x->o})
                if (n->isVar()) chainVars.insert(n->value);
            pending.clear();
            rows *= e;
            for (const auto& v : tv) seen.insert(v);
            continue;
          }
        }
        if (!flush()) return std::make_unique<detail::EmptyOp>("unknown term");
        OperatorPtr build = scanOf({t}, op, g, bound, ranges);
        if (!build) return std::make_unique<detail::EmptyOp>("unknown term");
        std::set<std::string> keys;
        for (const auto& v : tv)
          if (seen.count(v) && !bound.count(v)) keys.insert(v);
        std::set<std::string> visible;
        for (const auto& v : tv)
          if (bound.count(v)) visible.insert(v);
        chainEst *= e;
        for (const auto& v : tv) chainVars.insert(v);
        chain = std::make_unique<detail::HashJoinOp>(std::move(chain), std::move(build),
                                                     slotsOf(keys), slotsOf(visible), true);
        annotate(*chain, op, chainEst);
      } else {
        pending.push_back(t);
      }
      rows *= e;
      for (const auto& v : tv) seen.insert(v);
    }
    if (!flush()) return std::make_unique<detail::EmptyOp>("unknown term");
    chain->seedSafe = true;
    return chain;
  }

  // The variable a scan of `t` alone returns its rows ordered by (the first free position of
  // the index the store picks), or "" when that is no variable of the triple. Only for
  // graphs whose scans keep index order: the store's default graph, one graph, the union.
  static std::string orderedVariable(const Triple& t, const GraphSpec& g) {
    storage::QuadPattern pat;
    if (!t.s.isVar()) pat.s = 1;
    if (!t.p.isVar()) pat.p = 1;
    if (!t.o.isVar()) pat.o = 1;
    if (g.kind == GraphSpec::Kind::Store || g.kind == GraphSpec::Kind::Fixed)
      pat.g = 1;
    else if (g.kind != GraphSpec::Kind::Union)
      return "";
    const Node* spo[3] = {&t.s, &t.p, &t.o};
    static constexpr int kPositions[4][4] = {
        {0, 1, 2, 3}, {1, 2, 0, 3}, {2, 0, 1, 3}, {3, 0, 1, 2}};  // SPOG POSG OSPG GSPO
    for (int pos : kPositions[static_cast<int>(storage::chooseIndex(pat))]) {
      if (pos == 3) {
        if (pat.g) continue;
        return "";
      }
      const Node& n = *spo[pos];
      if (!n.isVar()) continue;
      int uses = 0;
      for (const Node* m : spo) uses += m->isVar() && m->value == n.value;
      return uses == 1 ? n.value : "";
    }
    return "";
  }

  // A merge join of `a` then `b` when both scans come ordered on the one variable they share
  // and neither sees a binding from outside (nullptr otherwise).
  OperatorPtr mergeJoin(const Triple& a, const Triple& b, const Op& op, const GraphSpec& g,
                        const std::set<std::string>& bound, const std::vector<RangeBound>& ranges,
                        double estimate) {
    std::set<std::string> va, shared;
    for (const Node* n : {&a.s, &a.p, &a.o})
      if (n->isVar()) va.insert(n->value);
    std::vector<int> all;
    for (const Node* n : {&a.s, &a.p, &a.o, &b.s, &b.p, &b.o}) {
      if (!n->isVar()) continue;
      if (bound.count(n->value)) return nullptr;
      for (const auto& r : ranges)
        if (r.var == n->value) return nullptr;
      all.push_back(vars_.slot(n->value));
    }
    for (const Node* n : {&b.s, &b.p, &b.o})
      if (n->isVar() && va.count(n->value)) shared.insert(n->value);
    if (shared.size() != 1) return nullptr;
    const std::string& v = *shared.begin();
    if (orderedVariable(a, g) != v || orderedVariable(b, g) != v) return nullptr;
    OperatorPtr left = scanOf({a}, op, g, bound, ranges);
    OperatorPtr right = scanOf({b}, op, g, bound, ranges);
    if (!left || !right) return nullptr;
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    auto o = std::make_unique<detail::MergeJoinOp>(std::move(left), std::move(right), vars_.slot(v),
                                                   std::move(all));
    annotate(*o, op, estimate);
    return o;
  }

  // What one index probe of `t` costs (in quads read) once the variables in `seen` are bound.
  double probeCost(const Triple& t, const std::set<std::string>& seen, const GraphSpec& g) {
    storage::QuadPattern shape;
    auto pos = [&](const Node& n, std::optional<storage::TermId>& out) {
      if (!n.isVar() || seen.count(n.value)) out = 1;  // the shape only: any id
    };
    if (t.p.isVar()) return kProbeCost;
    auto p = ctx_.find(t.p.termView());
    if (!p) return kProbeCost;
    shape.p = *p;
    pos(t.s, shape.s);
    pos(t.o, shape.o);
    if (g.kind == GraphSpec::Kind::Store || g.kind == GraphSpec::Kind::Fixed)
      shape.g = g.id;
    else if (g.kind == GraphSpec::Kind::Var)
      shape.namedGraphsOnly = true;
    return ctx_.snapshot().inMemory(shape) ? kMemoryProbeCost : kProbeCost;
  }

  // The estimate of `t`, counting the id range of a pushed-down filter on its object.
  double rangeEstimate(const Triple& t, const std::set<std::string>& bound,
                       const std::vector<RangeBound>& ranges) {
    double e = est_.triple(t, bound);
    if (!t.o.isVar() || bound.count(t.o.value) || t.s.isVar() == false || t.p.isVar()) return e;
    for (const auto& r : ranges) {
      if (r.var != t.o.value || !r.range) continue;
      auto p = ctx_.find(t.p.termView());
      if (!p) return 0;
      storage::QuadPattern pat;
      pat.p = *p;
      pat.objectRange = r.range;
      // Counted up to a cap (exact and cheap when the predicate is in memory); a range that
      // reaches it leaves the estimate as it was.
      constexpr std::uint64_t kRangeCap = 10000;
      const std::uint64_t n = est_.count(pat, kRangeCap);
      if (n < kRangeCap) e = std::min(e, static_cast<double>(n) + 0.01);
    }
    return e;
  }

  // One BgpScan over `triples` in the given order (nullptr when a constant is unknown).
  OperatorPtr scanOf(const std::vector<Triple>& ordered, const Op& op, const GraphSpec& g,
                     const std::set<std::string>& bound, const std::vector<RangeBound>& ranges) {
    std::vector<TriplePlan> plans;
    std::set<std::string> seen = bound;
    double estimate = 1;
    for (const auto& t : ordered) {
      estimate *= std::max(rangeEstimate(t, seen, ranges), 0.001);
      TriplePlan tp;
      tp.s = scanTerm(t.s);
      tp.p = scanTerm(t.p);
      tp.o = scanTerm(t.o);
      if ((!tp.s.isVar && !tp.s.id) || (!tp.p.isVar && !tp.p.id) || (!tp.o.isVar && !tp.o.id))
        return nullptr;
      tp.text = toSse(t.s) + " " + toSse(t.p) + " " + toSse(t.o);
      if (t.o.isVar() && !seen.count(t.o.value)) {
        // Intersect the ranges on this variable; add the dictionary range for the
        // non-canonical literals that the inline range cannot see.
        std::optional<std::pair<storage::TermId, storage::TermId>> r;
        for (const auto& rb : ranges) {
          if (rb.var != t.o.value || !rb.range) continue;
          if (!r) {
            r = rb.range;
          } else if (storage::idTag(r->first) == storage::idTag(rb.range->first)) {
            r->first = std::max<std::int64_t>(static_cast<std::int64_t>(r->first),
                                              static_cast<std::int64_t>(rb.range->first));
            r->second = std::min<std::int64_t>(static_cast<std::int64_t>(r->second),
                                               static_cast<std::int64_t>(rb.range->second));
          }
        }
        if (r) {
          if (static_cast<std::int64_t>(r->first) <= static_cast<std::int64_t>(r->second))
            tp.ranges.push_back({r->first, r->second, false});
          tp.ranges.push_back({1, kDictionaryIdLimit, true});
        }
      }
      for (const Node* n : {&t.s, &t.p, &t.o})
        if (n->isVar()) seen.insert(n->value);
      plans.push_back(std::move(tp));
    }
    auto o = std::make_unique<detail::BgpScanOp>(std::move(plans), g);
    annotate(*o, op, estimate);
    return o;
  }

  // Whether every predicate `path` follows has at most kSmallPath quads.
  bool smallPath(const query::Path& path) {
    constexpr std::uint64_t kSmallPath = 10000;
    if (path.kind == query::Path::Kind::NegatedSet) return false;
    if (path.kind == query::Path::Kind::Link) {
      auto id = ctx_.find(storage::Term::iri(path.iri));
      if (!id) return true;
      storage::QuadPattern pat;
      pat.p = *id;
      return est_.count(pat, kSmallPath + 1) <= kSmallPath;
    }
    for (const auto& c : path.children)
      if (!smallPath(c)) return false;
    return true;
  }

  double allQuads() {
    return est_.triple(Triple{Node::var("s"), Node::var("p"), Node::var("o")}, {});
  }

  // Quads of the predicates `path` follows (capped counts; a negated set counts everything).
  double pathQuads(const query::Path& path) {
    if (path.kind == query::Path::Kind::NegatedSet) return allQuads();
    if (path.kind == query::Path::Kind::Link) {
      auto id = ctx_.find(storage::Term::iri(path.iri));
      if (!id) return 0;
      storage::QuadPattern pat;
      pat.p = *id;
      return static_cast<double>(est_.count(pat, 1000000));
    }
    double n = 0;
    for (const auto& c : path.children) n += pathQuads(c);
    return n;
  }

  static bool zeroLength(const query::Path& path) {
    using K = query::Path::Kind;
    switch (path.kind) {
      case K::ZeroOrMore:
      case K::ZeroOrOne:
        return true;
      case K::Inverse:
        return zeroLength(path.children[0]);
      case K::Sequence:
        for (const auto& c : path.children)
          if (!zeroLength(c)) return false;
        return true;
      case K::Alternative:
        for (const auto& c : path.children)
          if (zeroLength(c)) return true;
        return false;
      default:
        return false;
    }
  }

  // Rows of one open of a path pattern: both ends fixed, about one; one end fixed, a few;
  // both free, every link of its predicates, and every node of the graph when the path
  // matches zero steps (`?x :p? ?y` pairs each node with itself).
  double pathEstimate(const PathPattern& p, const std::set<std::string>& bound) {
    const bool sBound = !p.s.isVar() || bound.count(p.s.value);
    const bool oBound = !p.o.isVar() || bound.count(p.o.value);
    if (sBound && oBound) return 1;
    if (sBound || oBound) return 100;
    double n = std::max(100.0, pathQuads(p.path));
    if (zeroLength(p.path)) n = std::max(n, allQuads());
    return n;
  }

  OperatorPtr planNode(const PathPattern& p, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    if (g.kind == GraphSpec::Kind::Var) return graphIter(op, g);
    auto o = std::make_unique<detail::PathOp>(scanTerm(p.s, true), p.path, scanTerm(p.o, true), g,
                                              toSse(op));
    annotate(*o, op, pathEstimate(p, bound));
    // From one constant over small predicates (a class or part-of hierarchy): evaluate it
    // now for an exact estimate, which decides whether its rows probe or hash what follows.
    const bool sBound = !p.s.isVar() || bound.count(p.s.value);
    const bool oBound = !p.o.isVar() || bound.count(p.o.value);
    if (sBound != oBound && !p.s.isVar() != !p.o.isVar() && smallPath(p.path)) {
      std::vector<storage::TermId> seed(vars_.size(), 0);
      o->open(ctx_, seed.data());
      o->estimate = std::max<double>(1, static_cast<double>(o->rows()));
    }
    return o;
  }

  OperatorPtr planNode(const Join& j, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    if (j.right->is<Service>() && !j.left->is<Service>()) {
      auto spec = serviceSpec(j.right->as<Service>());
      OperatorPtr left = plan(*j.left, g, bound);
      auto o = makeServiceJoinOp(std::move(left), std::move(spec));
      annotate(*o, op, 100);
      return o;
    }
    OperatorPtr l0 = plan(*j.left, g, bound);
    OperatorPtr r0 = plan(*j.right, g, bound);
    const double el = l0->estimate, er = r0->estimate;
    bool leftFirst = true;
    if (r0->seedSafe && l0->seedSafe)
      leftFirst = el <= er;
    else if (!r0->seedSafe && l0->seedSafe)
      leftFirst = false;
    const Op& first = leftFirst ? *j.left : *j.right;
    const Op& second = leftFirst ? *j.right : *j.left;
    OperatorPtr a = leftFirst ? std::move(l0) : std::move(r0);
    std::set<std::string> more = bound;
    for (auto& v : opt::certainVariables(first)) more.insert(v);
    outerRows_ = std::max(1.0, a->estimate);
    OperatorPtr b = plan(second, g, more);
    outerRows_ = 1;
    double est = a->estimate * std::max(1.0, b->estimate);
    if (b->seedSafe) {
      auto o = std::make_unique<detail::BindJoinOp>(std::move(a), std::move(b));
      annotate(*o, op, est);
      return o;
    }
    auto lv = opt::certainVariables(first), rv = opt::certainVariables(second);
    std::set<std::string> keys;
    for (auto& v : lv)
      if (rv.count(v)) keys.insert(v);
    b = plan(second, g, bound);
    auto o = std::make_unique<detail::HashJoinOp>(std::move(a), std::move(b), slotsOf(keys));
    annotate(*o, op, est);
    return o;
  }

  OperatorPtr planNode(const LeftJoin& j, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    OperatorPtr l = plan(*j.left, g, bound);
    std::set<std::string> more = bound;
    for (auto& v : opt::certainVariables(*j.left)) more.insert(v);
    OperatorPtr rBound = plan(*j.right, g, more);
    OperatorPtr rFree = plan(*j.right, g, bound);
    std::vector<CompiledExpr> filter;
    std::set<std::string> both = more;
    for (auto& v : opt::certainVariables(*j.right)) both.insert(v);
    for (const auto& e : j.filter) filter.push_back(compile(e, g, both));
    auto lv = opt::certainVariables(*j.left), rv = opt::certainVariables(*j.right);
    std::set<std::string> keys;
    for (auto& v : lv)
      if (rv.count(v)) keys.insert(v);
    // Probe per left row when that is cheaper than reading the right side once.
    const double probeCost = l->estimate * (1.0 + rBound->estimate);
    const double hashCost = 20.0 + rFree->estimate + l->estimate * 0.05;
    bool bind = rBound->seedSafe && (probeCost <= hashCost || keys.empty());
    double est = l->estimate * std::max(1.0, rBound->estimate);
    auto o = std::make_unique<detail::LeftJoinOp>(
        std::move(l), bind ? std::move(rBound) : std::move(rFree), std::move(filter), slotsOf(keys),
        bind, sseList(j.filter));
    annotate(*o, op, est);
    return o;
  }

  OperatorPtr planNode(const Filter& f, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    OperatorPtr in;
    if (f.input->is<Bgp>()) {
      std::vector<RangeBound> ranges;
      for (const auto& e : f.exprs) {
        if (e.kind == ExprKind::And) {
          for (const auto& a : e.args)
            if (auto r = rangeOf(a)) ranges.push_back(*r);
        } else if (auto r = rangeOf(e)) {
          ranges.push_back(*r);
        }
      }
      in = planBgp(f.input->as<Bgp>(), *f.input, g, bound, ranges);
    } else {
      in = plan(*f.input, g, bound);
    }
    std::set<std::string> rowVars = bound;
    for (auto& v : opt::certainVariables(*f.input)) rowVars.insert(v);
    std::vector<CompiledExpr> exprs;
    for (const auto& e : f.exprs) exprs.push_back(compile(e, g, rowVars));
    double est = in->estimate * 0.3;
    const bool safe = in->seedSafe && closedOver(f.exprs, *f.input);
    auto o = std::make_unique<detail::FilterOp>(std::move(in), std::move(exprs), sseList(f.exprs));
    annotate(*o, op, est);
    o->seedSafe = safe;
    return o;
  }

  OperatorPtr planNode(const Union& u, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    OperatorPtr l = plan(*u.left, g, bound), r = plan(*u.right, g, bound);
    double est = l->estimate + r->estimate;
    auto o = std::make_unique<detail::UnionOp>(std::move(l), std::move(r));
    annotate(*o, op, est);
    return o;
  }

  OperatorPtr planNode(const Minus& m, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    OperatorPtr l = plan(*m.left, g, bound), r = plan(*m.right, g, {});
    auto lv = opt::certainVariables(*m.left), rv = opt::certainVariables(*m.right);
    std::set<std::string> keys;
    for (auto& v : lv)
      if (rv.count(v)) keys.insert(v);
    // An anti-join by probing when the left side is small: the right side opened with each
    // left row (which binds the shared variables) instead of read whole into a hash table.
    bool probe = false;
    if (!keys.empty()) {
      std::set<std::string> more = bound;
      for (auto& v : lv) more.insert(v);
      outerRows_ = std::max(1.0, l->estimate);
      OperatorPtr rBound = plan(*m.right, g, more);
      outerRows_ = 1;
      const double probeCost = l->estimate * (1.0 + rBound->estimate);
      const double hashCost = 20.0 + r->estimate + l->estimate * 0.05;
      if (rBound->seedSafe && probeCost <= hashCost) {
        probe = true;
        r = std::move(rBound);
      }
    }
    double est = l->estimate;
    auto o = std::make_unique<detail::MinusOp>(std::move(l), std::move(r), slotsOf(keys), probe);
    annotate(*o, op, est);
    return o;
  }

  OperatorPtr graphIter(const Op& inner, const GraphSpec& g) {
    auto self = shared_from_this();
    const Op* innerOp = &inner;
    auto make = [self, innerOp](const GraphSpec& fixed) { return self->plan(*innerOp, fixed, {}); };
    GraphSpec sampleSpec;
    sampleSpec.kind = GraphSpec::Kind::Fixed;
    auto o =
        std::make_unique<detail::GraphIterOp>(g.slot, g.set, make, plan(inner, sampleSpec, {}));
    o->estimate = 100;
    o->width = vars_.size();
    return o;
  }

  // Whether `op` can run with every scan binding the GRAPH variable in place (instead of once
  // per named graph): non-empty BGPs combined by joins, optionals and unions, under filters
  // that do not mention the graph variable (inside GRAPH it is not in their scope).
  static bool graphSlotSafe(const Op& op, const std::string& gvar) {
    if (op.is<Bgp>()) return !op.as<Bgp>().triples.empty();
    if (op.is<Join>())
      return graphSlotSafe(*op.as<Join>().left, gvar) && graphSlotSafe(*op.as<Join>().right, gvar);
    if (op.is<Union>())
      return graphSlotSafe(*op.as<Union>().left, gvar) &&
             graphSlotSafe(*op.as<Union>().right, gvar);
    auto free = [&](const std::vector<Expr>& es) {
      for (const auto& e : es)
        if (opt::expressionVariables(e).count(gvar)) return false;
      return true;
    };
    if (op.is<LeftJoin>()) {
      const auto& j = op.as<LeftJoin>();
      return free(j.filter) && graphSlotSafe(*j.left, gvar) && graphSlotSafe(*j.right, gvar);
    }
    if (op.is<Filter>())
      return free(op.as<Filter>().exprs) && graphSlotSafe(*op.as<Filter>().input, gvar);
    return false;
  }

  OperatorPtr planNode(const Graph& gr, const Op& op, const GraphSpec&,
                       const std::set<std::string>& bound) {
    GraphSpec inner;
    if (!gr.name.isVar()) {
      auto id = ctx_.find(gr.name.termView());
      auto named = namedSet();
      if (!id || *id == storage::kDefaultGraph || isLocalId(*id) ||
          (named ? !std::binary_search(named->begin(), named->end(), *id)
                 : !ctx_.snapshot().graphExists(*id))) {
        inner.kind = GraphSpec::Kind::Nothing;
      } else {
        inner.kind = GraphSpec::Kind::Fixed;
        inner.id = *id;
      }
      return plan(*gr.input, inner, bound);
    }
    inner.kind = GraphSpec::Kind::Var;
    inner.slot = vars_.slot(gr.name.value);
    inner.set = namedSet();
    if (graphSlotSafe(*gr.input, gr.name.value)) {
      auto o = plan(*gr.input, inner, bound);
      o->certain.push_back(inner.slot);
      return o;
    }
    auto o = graphIter(*gr.input, inner);
    annotate(*o, op, 100);
    return o;
  }

  // SERVICE (query/eval/service.h): alone, or as the right side of a join fed the left
  // side's rows in batches (planNode(Join)).
  ServiceSpec serviceSpec(const Service& s) {
    if (s.endpoint.isVar())
      throw NotImplemented("SERVICE with a variable endpoint (SERVICE ?" + s.endpoint.value + ")");
    // Refused before any answer is sent; SILENT refusals come at the call, as an empty solution.
    if (ctx_.services && !s.silent) ctx_.services->check(s.endpoint.value);
    ServiceSpec spec{s.endpoint.value, s.text, s.silent, {}};
    for (const auto& v : algebra::inScopeVariables(*s.input))
      spec.vars.emplace_back(v, vars_.slot(v));
    return spec;
  }

  OperatorPtr planNode(const Service& s, const Op& op, const GraphSpec&,
                       const std::set<std::string>&) {
    auto o = makeServiceOp(serviceSpec(s));
    annotate(*o, op, 100);
    return o;
  }

  OperatorPtr planNode(const Extend& x, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    std::vector<const Extend*> chain{&x};
    while (chain.back()->input->is<Extend>()) chain.push_back(&chain.back()->input->as<Extend>());
    const Op& input = *chain.back()->input;
    OperatorPtr in = plan(input, g, bound);
    std::set<std::string> rowVars = bound;
    for (auto& v : opt::certainVariables(input)) rowVars.insert(v);
    std::vector<detail::Assignment> assignments;
    std::vector<Expr> exprs;
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      assignments.push_back(
          {vars_.slot((*it)->var), compile((*it)->expr, g, rowVars), toSse((*it)->expr)});
      exprs.push_back((*it)->expr);
      rowVars.insert((*it)->var);
    }
    double est = in->estimate;
    // Each assignment only reads variables its input always binds (or earlier assignments),
    // so a seed cannot change what it computes; a seed that binds the assigned variable to
    // another value drops the row (ExtendOp checks), as the join would.
    bool safe = in->seedSafe;
    std::set<std::string> known = opt::certainVariables(input);
    for (auto it = chain.rbegin(); it != chain.rend() && safe; ++it) {
      safe = closedOver({(*it)->expr}, known);
      known.insert((*it)->var);
    }
    auto o = std::make_unique<detail::ExtendOp>(std::move(in), std::move(assignments));
    annotate(*o, op, est);
    o->seedSafe = safe;
    return o;
  }

  OperatorPtr planNode(const Group& gr, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    OperatorPtr in = plan(*gr.input, g, bound);
    std::vector<detail::GroupKeyPlan> keys;
    std::string text = "(";
    for (const auto& k : gr.keys) {
      detail::GroupKeyPlan kp{compile(k.expr, g), -1};
      if (!k.var.empty())
        kp.slot = vars_.slot(k.var);
      else if (k.expr.kind == ExprKind::Variable)
        kp.slot = vars_.slot(k.expr.node.value);
      text += (text.size() > 1 ? " " : "") + toSse(k.expr);
      keys.push_back(std::move(kp));
    }
    text += ")";
    std::vector<detail::AggregatePlan> aggs;
    for (const auto& a : gr.aggregates) {
      detail::AggregatePlan ap;
      ap.name = a.aggregate.name;
      for (auto& ch : ap.name) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
      ap.distinct = a.aggregate.distinct;
      ap.star = a.aggregate.star;
      if (a.aggregate.hasSeparator) ap.separator = a.aggregate.separator;
      if (!a.aggregate.args.empty()) ap.arg = compile(a.aggregate.args[0], g);
      if (!ap.star && !ap.arg) ap.star = true;
      ap.slot = vars_.slot(a.var);
      text += " " + a.var + "=" + toSse(a.aggregate);
      aggs.push_back(std::move(ap));
    }
    double est = gr.keys.empty() ? 1 : std::max(1.0, in->estimate / 10);
    auto o =
        std::make_unique<detail::GroupOp>(std::move(in), std::move(keys), std::move(aggs), text);
    annotate(*o, op, est);
    return o;
  }

  OperatorPtr planNode(const Values& v, const Op& op, const GraphSpec&,
                       const std::set<std::string>&) {
    std::vector<std::vector<storage::TermId>> rows;
    for (const auto& r : v.rows) {
      std::vector<storage::TermId> ids(vars_.size(), 0);
      for (std::size_t i = 0; i < v.vars.size(); ++i)
        if (r[i]) ids[static_cast<std::size_t>(vars_.slot(v.vars[i]))] = ctx_.intern(*r[i]);
      rows.push_back(std::move(ids));
    }
    auto o = std::make_unique<detail::ValuesOp>(std::move(rows));
    annotate(*o, op, static_cast<double>(v.rows.size()));
    return o;
  }

  OperatorPtr orderBy(const OrderBy& ob, const Op& op, const GraphSpec& g,
                      const std::set<std::string>& bound, std::optional<std::uint64_t> topK) {
    OperatorPtr in = plan(*ob.input, g, bound);
    std::vector<detail::SortKey> keys;
    std::string text;
    for (const auto& k : ob.keys) {
      keys.push_back({compile(k.expr, g), k.descending});
      text += (text.empty() ? "" : " ") + std::string(k.descending ? "desc " : "") + toSse(k.expr);
    }
    double est = in->estimate;
    auto o = std::make_unique<detail::OrderByOp>(std::move(in), std::move(keys), topK, text);
    annotate(*o, op, est);
    return o;
  }

  OperatorPtr planNode(const OrderBy& ob, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    return orderBy(ob, op, g, bound, std::nullopt);
  }

  OperatorPtr project(const Project& p, const Op& op, const GraphSpec& g,
                      const std::set<std::string>& bound, OperatorPtr in) {
    std::set<std::string> innerBound;
    for (const auto& v : p.vars)
      if (bound.count(v)) innerBound.insert(v);
    if (!in) in = plan(*p.input, g, innerBound);
    std::vector<int> slots;
    std::string text = "(";
    for (const auto& v : p.vars) {
      slots.push_back(vars_.slot(v));
      text += (text.size() > 1 ? " ?" : "?") + v;
    }
    double est = in->estimate;
    auto o = std::make_unique<detail::ProjectOp>(std::move(in), std::move(slots), text + ")");
    annotate(*o, op, est);
    return o;
  }

  OperatorPtr planNode(const Project& p, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    return project(p, op, g, bound, nullptr);
  }

  OperatorPtr planNode(const Distinct& d, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    OperatorPtr in = plan(*d.input, g, bound);
    double est = in->estimate;
    auto o = std::make_unique<detail::DistinctOp>(std::move(in), false);
    annotate(*o, op, est);
    return o;
  }

  OperatorPtr planNode(const Reduced& d, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    OperatorPtr in = plan(*d.input, g, bound);
    double est = in->estimate;
    auto o = std::make_unique<detail::DistinctOp>(std::move(in), true);
    annotate(*o, op, est);
    return o;
  }

  OperatorPtr planNode(const Slice& s, const Op& op, const GraphSpec& g,
                       const std::set<std::string>& bound) {
    OperatorPtr in;
    // ORDER BY + LIMIT (possibly under a projection): keep only the first offset+limit rows.
    if (s.limit) {
      std::uint64_t k = s.offset.value_or(0) + *s.limit;
      const Op* inner = s.input.get();
      if (inner->is<OrderBy>()) {
        in = orderBy(inner->as<OrderBy>(), *inner, g, bound, k);
      } else if (inner->is<Project>() && inner->as<Project>().input->is<OrderBy>()) {
        const Project& p = inner->as<Project>();
        OperatorPtr sorted = orderBy(p.input->as<OrderBy>(), *p.input, g, {}, k);
        in = project(p, *inner, g, bound, std::move(sorted));
      }
    }
    if (!in) in = plan(*s.input, g, bound);
    double est = in->estimate;
    if (s.limit) est = std::min(est, static_cast<double>(*s.limit));
    auto o = std::make_unique<detail::SliceOp>(std::move(in), s.offset.value_or(0), s.limit);
    annotate(*o, op, est);
    return o;
  }

  ExecContext& ctx_;
  VariableTable& vars_;
  std::unique_ptr<StoreEstimator> own_;
  const StoreEstimator& est_;
  double outerRows_ = 1;  // how often the BGP being planned will be opened (bind joins)
};

}  // namespace

std::string PhysicalPlan::explain() const {
  std::string out;
  if (root) root->explain(out, 0);
  return out;
}

PhysicalPlan buildPlan(algebra::Op op, ExecContext& ctx, const storage::StoreStats* stats,
                       const std::vector<std::string>& extraVars, const StoreEstimator* estimator) {
  PhysicalPlan p;
  p.vars.slot(" ");  // slot 0 is never bound: rows are never empty
  varsOf(op, p.vars);
  for (const auto& v : extraVars) p.vars.slot(v);
  p.algebra = std::make_shared<const algebra::Op>(std::move(op));
  auto planner = std::make_shared<Planner>(ctx, p.vars, stats, estimator);
  p.root = planner->plan(*p.algebra, planner->defaultGraph(), {});
  p.keepAlive = planner;
  return p;
}

}  // namespace rkg::query::eval
