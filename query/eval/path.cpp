// SPDX-License-Identifier: MIT
// Property paths (SPARQL 1.1 §9, §18.4): links, inverse, sequence, alternative, negated sets,
// and the closures *, +, ? as breadth-first searches with visited sets (cycles terminate,
// zero-length paths included); GRAPH ?g over non-BGP patterns.
#include <algorithm>
#include <deque>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "query/eval/detail/operators.h"

namespace rkg::query::eval::detail {
namespace {

using Pairs = std::vector<std::pair<TermId, TermId>>;
using query::Path;

class PathEvaluator {
 public:
  PathEvaluator(ExecContext& ctx, const GraphSpec& graph) : ctx_(ctx), graph_(graph) {}

  // All (x, y) connected by `p`, with x = s and y = o where given (0 = free).
  Pairs eval(const Path& p, TermId s, TermId o) {
    ctx_.check();
    switch (p.kind) {
      case Path::Kind::Link: {
        auto id = ctx_.find(Term::iri(p.iri));
        Pairs out;
        if (!id) return out;
        scan(*id, s, o, [&](TermId a, TermId, TermId b) { out.emplace_back(a, b); });
        return out;
      }
      case Path::Kind::Inverse: {
        Pairs in = eval(p.children[0], o, s);
        for (auto& [a, b] : in) std::swap(a, b);
        return in;
      }
      case Path::Kind::Alternative: {
        Pairs out;
        for (const auto& c : p.children) {
          Pairs part = eval(c, s, o);
          out.insert(out.end(), part.begin(), part.end());
        }
        return out;
      }
      case Path::Kind::Sequence:
        return sequence(p, s, o);
      case Path::Kind::ZeroOrOne:
      case Path::Kind::ZeroOrMore:
      case Path::Kind::OneOrMore:
        return closure(p, s, o);
      case Path::Kind::NegatedSet:
        return negated(p, s, o);
    }
    return {};
  }

 private:
  template <class F>
  void scan(TermId p, TermId s, TermId o, F&& f) {
    storage::QuadPattern pat;
    if (p) pat.p = p;
    if (s) pat.s = s;
    if (o) pat.o = o;
    if ((s && isLocalId(s)) || (o && isLocalId(o))) return;
    bool dedupe = false;
    switch (graph_.kind) {
      case GraphSpec::Kind::Store:
        pat.g = storage::kDefaultGraph;
        break;
      case GraphSpec::Kind::Fixed:
        pat.g = graph_.id;
        break;
      case GraphSpec::Kind::Set:
        if (graph_.set->empty()) return;
        if (graph_.set->size() == 1)
          pat.g = graph_.set->front();
        else
          dedupe = true;
        break;
      case GraphSpec::Kind::Union:
        dedupe = true;
        break;
      default:
        return;
    }
    storage::QuadCursor c = ctx_.snapshot().scan(pat);
    storage::Quad q, prev;
    bool has = false;
    while (c.next(q)) {
      ctx_.check();
      if (graph_.kind == GraphSpec::Kind::Set && !graph_.inSet(q.g)) continue;
      if (dedupe) {
        if (has && prev.s == q.s && prev.p == q.p && prev.o == q.o) continue;
        prev = q;
        has = true;
      }
      f(q.s, q.p, q.o);
    }
  }

  // A sequence step by step from its bound end (from the start when neither is bound): the
  // pairs (x, m) so far are extended by each step's pairs from m, each m evaluated once per
  // step. A loop, not a recursion: a sequence may have thousands of steps.
  Pairs sequence(const Path& p, TermId s, TermId o) {
    const std::size_t n = p.children.size();
    const bool forward = s || !o;
    Pairs cur = forward ? eval(p.children[0], s, n == 1 ? o : 0)
                        : eval(p.children[n - 1], n == 1 ? s : 0, o);
    for (std::size_t k = 1; k < n && !cur.empty(); ++k) {
      const bool last = k + 1 == n;
      const Path& step = p.children[forward ? k : n - 1 - k];
      std::unordered_map<TermId, Pairs> memo;
      Pairs next;
      for (auto [a, b] : cur) {
        ctx_.check();
        const TermId m = forward ? b : a;
        auto it = memo.find(m);
        if (it == memo.end())
          it = memo.emplace(m, forward ? eval(step, m, last ? o : 0) : eval(step, last ? s : 0, m))
                   .first;
        for (auto [c, d] : it->second) next.emplace_back(forward ? a : c, forward ? d : b);
      }
      cur = std::move(next);
    }
    return cur;
  }

  std::vector<TermId> allNodes() {
    std::unordered_set<TermId> seen;
    std::vector<TermId> nodes;
    scan(0, 0, 0, [&](TermId a, TermId, TermId b) {
      if (seen.insert(a).second) nodes.push_back(a);
      if (seen.insert(b).second) nodes.push_back(b);
    });
    return nodes;
  }

  // Nodes reachable from `start` by one or more steps of `p` (forward or backward).
  std::vector<TermId> reach(const Path& p, TermId start, bool forward, bool once, TermId stopAt) {
    std::unordered_set<TermId> visited;
    std::vector<TermId> out;
    std::deque<TermId> queue{start};
    while (!queue.empty()) {
      TermId n = queue.front();
      queue.pop_front();
      Pairs step = forward ? eval(p, n, 0) : eval(p, 0, n);
      for (auto [a, b] : step) {
        TermId m = forward ? b : a;
        if (!visited.insert(m).second) continue;
        out.push_back(m);
        if (m == stopAt) return out;
        if (!once) queue.push_back(m);
      }
    }
    return out;
  }

  Pairs closure(const Path& p, TermId s, TermId o) {
    const Path& inner = p.children[0];
    const bool zero = p.kind != Path::Kind::OneOrMore;
    const bool once = p.kind == Path::Kind::ZeroOrOne;
    Pairs out;
    auto from = [&](TermId start, bool forward, TermId stopAt) {
      std::vector<TermId> r = reach(inner, start, forward, once, stopAt);
      bool hasSelf = false;
      for (TermId m : r) hasSelf |= m == start;
      if (zero && !hasSelf) r.insert(r.begin(), start);
      return r;
    };
    if (s) {
      for (TermId y : from(s, true, o))
        if (!o || y == o) out.emplace_back(s, y);
    } else if (o) {
      for (TermId x : from(o, false, 0)) out.emplace_back(x, o);
    } else {
      std::vector<TermId> starts;
      if (zero) {
        starts = allNodes();
      } else {
        std::unordered_set<TermId> seen;
        for (auto [a, b] : eval(inner, 0, 0))
          if (seen.insert(a).second) starts.push_back(a);
      }
      for (TermId x : starts)
        for (TermId y : from(x, true, 0)) out.emplace_back(x, y);
    }
    return out;
  }

  Pairs negated(const Path& p, TermId s, TermId o) {
    std::set<TermId> fwd, inv;
    bool anyFwd = false, anyInv = false;
    for (const auto& c : p.children) {
      bool inverse = c.kind == Path::Kind::Inverse;
      const std::string& iri = inverse ? c.children[0].iri : c.iri;
      auto id = ctx_.find(Term::iri(iri));
      (inverse ? anyInv : anyFwd) = true;
      if (id) (inverse ? inv : fwd).insert(*id);
    }
    Pairs out;
    if (anyFwd || !anyInv)
      scan(0, s, o, [&](TermId a, TermId pr, TermId b) {
        if (!fwd.count(pr)) out.emplace_back(a, b);
      });
    if (anyInv)
      scan(0, o, s, [&](TermId a, TermId pr, TermId b) {
        if (!inv.count(pr)) out.emplace_back(b, a);
      });
    return out;
  }

  ExecContext& ctx_;
  const GraphSpec& graph_;
};

}  // namespace

PathOp::PathOp(ScanTerm s, query::Path path, ScanTerm o, GraphSpec graph, std::string text)
    : s_(s), o_(o), path_(std::move(path)), graph_(std::move(graph)), text_(std::move(text)) {
  seedSafe = true;
}

void PathOp::open(ExecContext& ctx, const TermId* seed) {
  results_ = Batch(width);
  pos_ = 0;
  TermId s = s_.isVar ? seed[s_.slot] : s_.id;
  TermId o = o_.isVar ? seed[o_.slot] : o_.id;
  if ((!s_.isVar && !s) || (!o_.isVar && !o)) return;
  PathEvaluator ev(ctx, graph_);
  Pairs pairs = ev.eval(path_, s, o);
  // With variables at both ends a zero-length path only relates nodes of the graph, even
  // when a binding that flows in names some other term.
  auto inGraph = [&](TermId n) {
    if (isLocalId(n)) return false;
    std::vector<std::optional<TermId>> graphs;
    switch (graph_.kind) {
      case GraphSpec::Kind::Store:
        graphs.push_back(storage::kDefaultGraph);
        break;
      case GraphSpec::Kind::Fixed:
        graphs.push_back(graph_.id);
        break;
      case GraphSpec::Kind::Union:
        graphs.push_back(std::nullopt);
        break;
      case GraphSpec::Kind::Set:
        for (TermId g : *graph_.set) graphs.push_back(g);
        break;
      default:
        break;
    }
    for (const auto& g : graphs) {
      storage::QuadPattern ps, po;
      ps.s = n;
      po.o = n;
      ps.g = po.g = g;
      if (ctx.snapshot().count(ps, 1) || ctx.snapshot().count(po, 1)) return true;
    }
    return false;
  };
  const bool bothVars = s_.isVar && o_.isVar;
  std::vector<TermId> row(width);
  for (auto [a, b] : pairs) {
    if (bothVars && a == b && (s || o) && !inGraph(a)) continue;
    std::copy(seed, seed + width, row.begin());
    if (s_.isVar) {
      if (row[s_.slot] && row[s_.slot] != a) continue;
      row[s_.slot] = a;
    } else if (a != s) {
      continue;
    }
    if (o_.isVar) {
      if (row[o_.slot] && row[o_.slot] != b) continue;
      row[o_.slot] = b;
    } else if (b != o) {
      continue;
    }
    results_.push(row.data());
  }
}

bool PathOp::next(Batch& out) {
  out.clear();
  while (pos_ < results_.rows() && !out.full()) out.push(results_.row(pos_++));
  return !out.empty();
}

void PathOp::explain(std::string& out, int depth) const {
  indent(out, depth);
  out += "Path " + graph_.describe() + " " + text_ + "  [est " +
         std::to_string(static_cast<long long>(estimate)) + "]\n";
}

// ---- GraphIter ----

GraphIterOp::GraphIterOp(int slot, std::shared_ptr<const std::vector<TermId>> allowed, Factory make,
                         OperatorPtr sample)
    : slot_(slot),
      allowed_(std::move(allowed)),
      make_(std::move(make)),
      sample_(std::move(sample)) {}

void GraphIterOp::open(ExecContext& ctx, const TermId* seed) {
  results_ = Batch(width);
  pos_ = 0;
  std::vector<TermId> graphs;
  if (seed[slot_]) {
    TermId g = seed[slot_];
    if (allowed_ ? std::binary_search(allowed_->begin(), allowed_->end(), g)
                 : ctx.snapshot().graphExists(g))
      graphs.push_back(g);
  } else {
    graphs = allowed_ ? *allowed_ : ctx.snapshot().namedGraphs();
  }
  Batch b(width);
  for (TermId g : graphs) {
    if (isLocalId(g)) continue;
    GraphSpec spec;
    spec.kind = GraphSpec::Kind::Fixed;
    spec.id = g;
    OperatorPtr inner = make_(spec);
    inner->open(ctx, seed);
    while (inner->next(b)) {
      for (std::size_t i = 0; i < b.rows(); ++i) {
        TermId* r = b.row(i);
        if (r[slot_] && r[slot_] != g) continue;
        r[slot_] = g;
        results_.push(r);
      }
    }
    inner->close();
  }
}

bool GraphIterOp::next(Batch& out) {
  out.clear();
  while (pos_ < results_.rows() && !out.full()) out.push(results_.row(pos_++));
  return !out.empty();
}

void GraphIterOp::explain(std::string& out, int depth) const {
  indent(out, depth);
  out += "GraphIter #" + std::to_string(slot_) + "  [est " +
         std::to_string(static_cast<long long>(estimate)) + "]\n";
  if (sample_) sample_->explain(out, depth + 1);
}

}  // namespace rkg::query::eval::detail
