// SPDX-License-Identifier: MIT
// Pass: the triples of each BGP in a greedy order from the store's cardinality estimates.
#include <limits>

#include "query/opt/detail/passes.h"

namespace rkg::query::opt {

std::vector<algebra::Triple> orderTriples(std::vector<algebra::Triple> triples,
                                          std::set<std::string> bound, const Estimator& est) {
  std::vector<algebra::Triple> out;
  out.reserve(triples.size());
  auto shares = [&](const algebra::Triple& t) {
    for (const query::Node* n : {&t.s, &t.p, &t.o})
      if (n->isVar() && bound.count(n->value)) return true;
    return false;
  };
  while (!triples.empty()) {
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
