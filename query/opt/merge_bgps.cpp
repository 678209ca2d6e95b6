// SPDX-License-Identifier: MIT
// Pass: Join(BGP, BGP) becomes one BGP, so join ordering sees all of its triples.
#include "query/opt/detail/passes.h"

namespace rkg::query::opt::detail {

algebra::Op mergeBgps(algebra::Op op) {
  forEachChild(op, [](algebra::Op& c) { c = mergeBgps(std::move(c)); });
  if (op.is<algebra::Join>()) {
    auto& j = op.as<algebra::Join>();
    if (j.left->is<algebra::Bgp>() && j.right->is<algebra::Bgp>()) {
      algebra::Bgp merged = j.left->as<algebra::Bgp>();
      for (auto& t : j.right->as<algebra::Bgp>().triples) merged.triples.push_back(t);
      return algebra::Op{std::move(merged)};
    }
  }
  return op;
}

}  // namespace rkg::query::opt::detail
