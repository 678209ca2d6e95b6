// SPDX-License-Identifier: MIT
// Pass: the triples of each BGP in a greedy order from the store's cardinality estimates.
#include <limits>
#include <queue>
#include <unordered_map>

#include "query/opt/detail/passes.h"

namespace rkg::query::opt {
namespace {

// A large BGP in O(n log n) estimates: each triple is estimated once with the variables bound
// at the start; the cheapest leads, then always the cheapest triple sharing a variable with
// those placed (or, when none does, the cheapest left).
std::vector<algebra::Triple> orderLarge(std::vector<algebra::Triple> triples,
                                        const std::set<std::string>& bound, const Estimator& est) {
  const std::size_t n = triples.size();
  std::vector<double> cost(n);
  std::unordered_map<std::string, std::vector<std::size_t>> byVar;
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 256 == 0) est.check();
    cost[i] = est.triple(triples[i], bound);
    for (const query::Node* v : {&triples[i].s, &triples[i].p, &triples[i].o})
      if (v->isVar()) byVar[v->value].push_back(i);
  }
  using Entry = std::pair<double, std::size_t>;  // cost, index: the cheapest, then the first
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> connected, all;
  for (std::size_t i = 0; i < n; ++i) all.push({cost[i], i});
  std::vector<bool> placed(n, false), queued(n, false);
  std::set<std::string> boundNow = bound;
  auto bind = [&](const std::string& v) {
    if (!boundNow.insert(v).second) return;
    for (std::size_t j : byVar[v])
      if (!placed[j] && !queued[j]) {
        queued[j] = true;
        connected.push({cost[j], j});
      }
  };
  for (const auto& v : bound)
    if (byVar.count(v)) {
      boundNow.erase(v);
      bind(v);
    }
  std::vector<algebra::Triple> out;
  out.reserve(n);
  while (out.size() < n) {
    auto& from = connected.empty() ? all : connected;
    const std::size_t i = from.top().second;
    from.pop();
    if (placed[i]) continue;
    placed[i] = true;
    for (const query::Node* v : {&triples[i].s, &triples[i].p, &triples[i].o})
      if (v->isVar()) bind(v->value);
    out.push_back(std::move(triples[i]));
  }
  return out;
}

}  // namespace

std::vector<algebra::Triple> orderTriples(std::vector<algebra::Triple> triples,
                                          std::set<std::string> bound, const Estimator& est) {
  if (triples.size() > kGreedyTriples) return orderLarge(std::move(triples), bound, est);
  std::vector<algebra::Triple> out;
  out.reserve(triples.size());
  auto shares = [&](const algebra::Triple& t) {
    for (const query::Node* n : {&t.s, &t.p, &t.o})
      if (n->isVar() && bound.count(n->value)) return true;
    return false;
  };
  while (!triples.empty()) {
    est.check();
    std::size_t best = 0;
    double bestCost = std::numeric_limits<double>::infinity();
    bool bestShares = false;
    for (std::size_t i = 0; i < triples.size(); ++i) {
      double c = est.triple(triples[i], bound);
      bool sh = shares(triples[i]);
      // Connected triples first (no cross products) unless a disconnected one is tiny.
      bool better = (sh && !bestShares && !(c <= 1 && bestCost <= 1)) ||
                    (sh == bestShares && c < bestCost) || (!bestShares && !sh && c < bestCost);
      if (i == 0 || better) {
        best = i;
        bestCost = c;
        bestShares = sh;
      }
    }
    for (const query::Node* n : {&triples[best].s, &triples[best].p, &triples[best].o})
      if (n->isVar()) bound.insert(n->value);
    out.push_back(std::move(triples[best]));
    triples.erase(triples.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return out;
}

namespace detail {

algebra::Op orderJoins(algebra::Op op, const Estimator& est) {
  forEachChild(op, [&](algebra::Op& c) { c = orderJoins(std::move(c), est); });
  if (op.is<algebra::Bgp>()) {
    auto& b = op.as<algebra::Bgp>();
    b.triples = orderTriples(std::move(b.triples), {}, est);
  }
  return op;
}

}  // namespace detail
}  // namespace rkg::query::opt
