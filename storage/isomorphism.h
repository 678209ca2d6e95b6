// SPDX-License-Identifier: MIT
// Dataset isomorphism (RDF 1.1 Concepts §3.6, extended to quads): equal up to blank-node labels.
#pragma once

#include <string>
#include <vector>

#include "storage/term.h"

namespace rkg::storage {

/// A quad of owned terms; `graph` with an empty value is the default graph.
struct TermQuad {
  Term subject, predicate, object, graph;
  bool operator==(const TermQuad&) const = default;
  auto operator<=>(const TermQuad&) const = default;
};

/// True when a bijection between the blank nodes of `a` and `b` maps the set of quads of `a`
/// onto that of `b`. Duplicates are ignored (datasets are sets). Literals compare as terms
/// (exact lexical form); language tags compare case-insensitively. When they differ, `why`
/// (if given) receives a short description of one difference.
bool isomorphic(std::vector<TermQuad> a, std::vector<TermQuad> b, std::string* why = nullptr);

}  // namespace rkg::storage
