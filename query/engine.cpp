// SPDX-License-Identifier: MIT
// The query pipeline in one place: parse -> algebra -> optimize -> plan -> evaluate -> sink.
#include "query/engine.h"

#include <algorithm>
#include <unordered_set>

#include "query/algebra/algebra.h"
#include "query/eval/eval.h"
#include "query/parse/parser.h"

namespace rkg::query {
namespace {

using Clock = std::chrono::steady_clock;
using storage::Term;
using storage::TermId;

double microsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

// The RDF dataset of a query from the protocol's graph lists, else from FROM / FROM NAMED.
eval::Dataset makeDataset(const storage::Snapshot& snap, const algebra::Query& q,
                          const QueryOptions& options) {
  eval::Dataset ds;
  ds.unionDefault = options.unionDefaultGraph;
  const bool protocol = !options.defaultGraphUris.empty() || !options.namedGraphUris.empty();
  const auto& from = protocol ? options.defaultGraphUris : q.from;
  const auto& named = protocol ? options.namedGraphUris : q.fromNamed;
  auto ids = [&](const std::vector<std::string>& iris) { return eval::graphIds(snap, iris); };
  if (!from.empty() || (!named.empty() && !protocol)) ds.defaultGraphs = ids(from);
  if (!named.empty() || (!from.empty() && !protocol)) ds.namedGraphs = ids(named);
  if (protocol && from.empty() && !named.empty()) ds.defaultGraphs = std::vector<TermId>{};
  if (protocol && named.empty() && !from.empty()) ds.namedGraphs = std::vector<TermId>{};
  return ds;
}

// The variables a SELECT returns: those of the outermost projection.
std::vector<std::string> projection(const algebra::Op& op) {
  const algebra::Op* o = &op;
  for (;;) {
    if (o->is<algebra::Slice>())
      o = o->as<algebra::Slice>().input.get();
    else if (o->is<algebra::Distinct>())
      o = o->as<algebra::Distinct>().input.get();
    else if (o->is<algebra::Reduced>())
      o = o->as<algebra::Reduced>().input.get();
    else
      break;
  }
  if (o->is<algebra::Project>()) return o->as<algebra::Project>().vars;
  std::vector<std::string> out;
  for (auto& v : algebra::inScopeVariables(op))
    if (!v.empty() && v[0] != '?' && v[0] != '.') out.push_back(v);
  return out;
}

std::vector<std::string> templateVariables(const algebra::Query& q) {
  std::vector<std::string> out;
  for (const auto& t : q.constructTemplate)
    for (const Node* n : {&t.s, &t.p, &t.o})
      if (n->isVar()) out.push_back(n->value);
  for (const auto& n : q.describe)
    if (n.isVar()) out.push_back(n.value);
  return out;
}

// A set of triples of ids (CONSTRUCT and DESCRIBE send each triple once): the triples in
// one array, an open-addressing table of their positions (4 bytes a slot) to find them.
class TripleSet {
 public:
  /// False when `t` was already in the set.
  bool insert(const std::array<TermId, 3>& t) {
    if ((triples_.size() + 1) * 2 > table_.size()) grow();
    const std::size_t mask = table_.size() - 1;
    std::size_t i = hash(t) & mask;
    for (; table_[i] != 0; i = (i + 1) & mask)
      if (triples_[table_[i] - 1] == t) return false;
    triples_.push_back(t);
    table_[i] = static_cast<std::uint32_t>(triples_.size());
    return true;
  }

 private:
  static std::size_t hash(const std::array<TermId, 3>& t) {
    std::uint64_t h = t[0] * 0x9E3779B97F4A7C15ull;
    h = (h ^ (h >> 29) ^ t[1]) * 0xBF58476D1CE4E5B9ull;
    h = (h ^ (h >> 32) ^ t[2]) * 0x94D049BB133111EBull;
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
  void grow() {
    const std::size_t n = std::max<std::size_t>(256, table_.size() * 2);
    table_.assign(n, 0);
    for (std::size_t j = 0; j < triples_.size(); ++j) {
      std::size_t i = hash(triples_[j]) & (n - 1);
      while (table_[i] != 0) i = (i + 1) & (n - 1);
      table_[i] = static_cast<std::uint32_t>(j + 1);
    }
  }

  std::vector<std::array<TermId, 3>> triples_;
  std::vector<std::uint32_t> table_;  ///< 0 = empty, else position in triples_ + 1
};

// A CONSTRUCT template resolved once per query: each position is a row slot, a constant's
// id or a blank-node label (a fresh node per solution, §16.2).
class ConstructTemplate {
 public:
  ConstructTemplate(const std::vector<algebra::Triple>& triples, const eval::VariableTable& vars,
                    eval::ExecContext& ctx)
      : ctx_(ctx) {
    for (const auto& t : triples) {
      std::array<Position, 3> pos;
      const Node* nodes[3] = {&t.s, &t.p, &t.o};
      for (int i = 0; i < 3; ++i) {
        const Node& n = *nodes[i];
        if (n.isVar()) {
          pos[i] = {Position::Slot, vars.find(n.value)};
        } else if (n.isBlank()) {
          auto it = std::find(labels_.begin(), labels_.end(), n.value);
          pos[i] = {Position::Blank, static_cast<int>(it - labels_.begin())};
          if (it == labels_.end()) labels_.push_back(n.value);
        } else {
          pos[i] = {Position::Constant, 0, ctx.intern(n.term())};
        }
      }
      triples_.push_back(pos);
    }
    blankIds_.resize(labels_.size());
  }

  std::size_t size() const { return triples_.size(); }

  /// Forgets the blank nodes of the previous solution.
  void startSolution(std::uint64_t solution) {
    solution_ = solution;
    std::fill(blankIds_.begin(), blankIds_.end(), 0);
  }

  /// The ids of template triple `t` for `row`; false when a variable in it is unbound.
  bool instantiate(std::size_t t, const TermId* row, std::array<TermId, 3>& ids) {
    for (int i = 0; i < 3; ++i) {
      const Position& p = triples_[t][i];
      switch (p.kind) {
        case Position::Slot:
          ids[i] = p.index >= 0 ? row[p.index] : 0;
          break;
        case Position::Constant:
          ids[i] = p.id;
          break;
        case Position::Blank:
          ids[i] = blankId(p.index);
          break;
      }
      if (ids[i] == 0) return false;
    }
    return true;
  }

 private:
  struct Position {
    enum Kind : std::uint8_t { Slot, Constant, Blank } kind = Slot;
    int index = -1;  ///< row slot or label number
    TermId id = 0;   ///< constants
  };

  TermId blankId(int label) {
    TermId& id = blankIds_[label];
    if (id == 0)
      id = ctx_.intern(Term::blank("c" + std::to_string(solution_) + "_" + labels_[label]));
    return id;
  }

  eval::ExecContext& ctx_;
  std::vector<std::array<Position, 3>> triples_;
  std::vector<std::string> labels_;
  std::vector<TermId> blankIds_;
  std::uint64_t solution_ = 0;
};

// Streams the concise bounded description of `resource` (its triples in the default graph,
// recursively through blank-node objects).
void describeResource(eval::ExecContext& ctx, TermId resource, std::unordered_set<TermId>& done,
                      TripleSet& sent, ResultSink& sink, std::uint64_t& rows) {
  if (!done.insert(resource).second || eval::isLocalId(resource)) return;
  const eval::Dataset& ds = ctx.dataset();
  std::vector<TermId> graphs;
  bool any = false;
  if (ds.defaultGraphs)
    graphs = *ds.defaultGraphs;
  else if (ds.unionDefault)
    any = true;
  else
    graphs = {storage::kDefaultGraph};
  std::vector<TermId> blanks;
  auto emit = [&](const storage::Quad& q) {
    if (!sent.insert({q.s, q.p, q.o})) return;
    sink.triple(ctx.term(q.s).view(), ctx.term(q.p).view(), ctx.term(q.o).view());
    ++rows;
    if (storage::idTag(q.o) == storage::IdTag::Blank) blanks.push_back(q.o);
  };
  storage::Quad q;
  if (any) {
    storage::QuadPattern p;
    p.s = resource;
    for (auto c = ctx.snapshot().scan(p); c.next(q);) emit(q);
  }
  for (TermId g : graphs) {
    storage::QuadPattern p;
    p.s = resource;
    p.g = g;
    for (auto c = ctx.snapshot().scan(p); c.next(q);) emit(q);
  }
  for (TermId b : blanks) describeResource(ctx, b, done, sent, sink, rows);
}

}  // namespace

struct QueryEngine::Impl {
  std::mutex mutex;
  std::shared_ptr<const storage::StoreStats> stats;
  Clock::time_point statsTime;
  // Capped counts of constant patterns (join-order estimates), kept as long as the stats.
  eval::CountCache counts;

  // Snapshot::stats() counts every quad and term (tens of milliseconds on a million quads)
  // while the per-predicate table it reads only changes when a bulk load analyzes, so the
  // copy is refreshed rarely; invalidateStatistics() forces it after large writes.
  static constexpr std::chrono::seconds kStatsLifetime{300};

  std::shared_ptr<const storage::StoreStats> statistics(const storage::Snapshot& snap) {
    std::lock_guard lock(mutex);
    if (!stats || Clock::now() - statsTime > kStatsLifetime) {
      stats = std::make_shared<storage::StoreStats>(snap.stats());
      statsTime = Clock::now();
      counts.clear();
    }
    return stats;
  }
};

QueryEngine::QueryEngine() : impl_(std::make_unique<Impl>()) {}
QueryEngine::~QueryEngine() = default;

void QueryEngine::invalidateStatistics() const {
  std::lock_guard lock(impl_->mutex);
  impl_->stats.reset();
  impl_->counts.clear();
}

QueryStats QueryEngine::execute(const storage::Snapshot& snapshot, std::string_view sparql,
                                const QueryOptions& options, ResultSink& sink) const {
  QueryStats st;
  // 1. Parse and translate to the algebra of §18.
  auto t0 = Clock::now();
  parse::Options po;
  po.baseIri = options.baseIri;
  po.maxDepth = options.maxDepth;
  po.deadline = options.deadline;
  algebra::Query q = algebra::translate(parse::parseQuery(sparql, po));
  st.parseMicros = microsSince(t0);

  // 2. The dataset and the per-query context (deadline, cancellation, term cache).
  eval::ExecContext ctx(snapshot, makeDataset(snapshot, q, options), q.baseIri, options.deadline,
                        options.cancel);
  ctx.services = options.services;
  std::shared_ptr<const storage::StoreStats> cached;
  const storage::StoreStats* stats = options.statistics;
  if (!stats) stats = (cached = impl_->statistics(snapshot)).get();

  // 3. Optimize with estimates from the store.
  t0 = Clock::now();
  eval::StoreEstimator estimator(ctx, stats, options.statistics ? nullptr : &impl_->counts);
  algebra::Op op = opt::optimize(std::move(q.op), options.optimizer, &estimator, &st.passes);
  st.optimizeMicros = microsSince(t0);

  // 4. Physical plan.
  t0 = Clock::now();
  std::vector<std::string> resultVars;
  if (q.form == ast::QueryForm::Select) resultVars = projection(op);
  eval::PhysicalPlan plan =
      eval::buildPlan(std::move(op), ctx, stats, templateVariables(q), &estimator);
  st.planMicros = microsSince(t0);

  // 5. Evaluate into the sink.
  t0 = Clock::now();
  const std::uint64_t limit = options.rowLimit ? options.rowLimit : UINT64_MAX;
  switch (q.form) {
    case ast::QueryForm::Select: {
      st.form = QueryForm::Select;
      std::vector<int> slots;
      for (const auto& v : resultVars) slots.push_back(plan.vars.find(v));
      std::vector<std::optional<storage::TermView>> values(slots.size());
      sink.begin(resultVars);
      eval::forEachSolution(plan, ctx, [&](const TermId* row) {
        if (st.rows >= limit) {
          st.truncated = true;
          return false;
        }
        for (std::size_t i = 0; i < slots.size(); ++i) {
          TermId id = slots[i] >= 0 ? row[slots[i]] : 0;
          values[i] = id ? std::optional(ctx.term(id).view()) : std::nullopt;
        }
        sink.row(values);
        ++st.rows;
        return true;
      });
      sink.end();
      break;
    }
    case ast::QueryForm::Ask: {
      st.form = QueryForm::Ask;
      bool found = false;
      eval::forEachSolution(plan, ctx, [&](const TermId*) {
        found = true;
        return false;
      });
      sink.boolean(found);
      break;
    }
    case ast::QueryForm::Construct: {
      st.form = QueryForm::Construct;
      sink.beginGraph();
      ConstructTemplate tmpl(q.constructTemplate, plan.vars, ctx);
      TripleSet sent;
      std::uint64_t solution = 0;
      eval::forEachSolution(plan, ctx, [&](const TermId* row) {
        tmpl.startSolution(++solution);
        for (std::size_t t = 0; t < tmpl.size(); ++t) {
          std::array<TermId, 3> ids;
          if (!tmpl.instantiate(t, row, ids)) continue;
          const Term& s = ctx.term(ids[0]);
          const Term& p = ctx.term(ids[1]);
          if (s.isLiteral() || !p.isIri()) continue;
          if (!sent.insert(ids)) continue;
          if (st.rows >= limit) {
            st.truncated = true;
            return false;
          }
          sink.triple(s.view(), p.view(), ctx.term(ids[2]).view());
          ++st.rows;
        }
        return true;
      });
      sink.endGraph();
      break;
    }
    case ast::QueryForm::Describe: {
      st.form = QueryForm::Describe;
      sink.beginGraph();
      std::vector<TermId> resources;
      std::vector<int> varSlots;
      for (const auto& n : q.describe) {
        if (n.isVar())
          varSlots.push_back(plan.vars.find(n.value));
        else if (auto id = ctx.find(n.term()))
          resources.push_back(*id);
      }
      if (!varSlots.empty())
        eval::forEachSolution(plan, ctx, [&](const TermId* row) {
          for (int s : varSlots)
            if (s >= 0 && row[s]) resources.push_back(row[s]);
          return true;
        });
      std::unordered_set<TermId> done;
      TripleSet sent;
      for (TermId r : resources) describeResource(ctx, r, done, sent, sink, st.rows);
      sink.endGraph();
      break;
    }
  }
  st.evalMicros = microsSince(t0);
  return st;
}

std::string QueryEngine::explain(const storage::Snapshot& snapshot, std::string_view sparql,
                                 const QueryOptions& options) const {
  parse::Options po;
  po.baseIri = options.baseIri;
  po.maxDepth = options.maxDepth;
  po.deadline = options.deadline;
  algebra::Query q = algebra::translate(parse::parseQuery(sparql, po));
  eval::ExecContext ctx(snapshot, makeDataset(snapshot, q, options), q.baseIri, options.deadline,
                        options.cancel);
  ctx.services = options.services;
  std::shared_ptr<const storage::StoreStats> cached;
  const storage::StoreStats* stats = options.statistics;
  if (!stats) stats = (cached = impl_->statistics(snapshot)).get();
  std::string out = "algebra:\n" + algebra::toSse(q.op) + "\n";
  eval::StoreEstimator estimator(ctx, stats, options.statistics ? nullptr : &impl_->counts);
  std::vector<opt::PassTiming> passes;
  algebra::Op op = opt::optimize(std::move(q.op), options.optimizer, &estimator, &passes);
  out += "optimized:\n" + algebra::toSse(op) + "\n";
  eval::PhysicalPlan plan =
      eval::buildPlan(std::move(op), ctx, stats, templateVariables(q), &estimator);
  out += "plan:\n" + plan.explain();
  return out;
}

}  // namespace rkg::query
