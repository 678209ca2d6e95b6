// SPDX-License-Identifier: MIT
// SPARQL 1.1 Query and Update parser: text -> AST (query/parse/ast.h).
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "query/error.h"
#include "query/parse/ast.h"

namespace rkg::query::parse {

struct Options {
  /// The base IRI relative IRIs resolve against before any BASE (empty: relative IRIs are
  /// resolved only against a BASE in the text, else kept as written).
  std::string baseIri;
  /// Prefixes known before the prologue (prefix without ':', namespace IRI).
  std::vector<std::pair<std::string, std::string>> prefixes;
  /// The deepest AST the parser builds (nesting, and chains that nest: binary operators,
  /// UNION branches, group elements, SELECT expressions); beyond it LimitExceeded
  /// "max-query-depth". Every later stage recurses at most this deep.
  unsigned maxDepth = 400;
  /// Parsing past this point throws DeadlineExceeded.
  std::optional<std::chrono::steady_clock::time_point> deadline;
};

/// Parses a SPARQL 1.1 query (Query production [2]); throws ParseError.
ast::Query parseQuery(std::string_view text, const Options& options = {});

/// Parses a SPARQL 1.1 update request (Update production [29]); throws ParseError.
ast::Update parseUpdate(std::string_view text, const Options& options = {});

}  // namespace rkg::query::parse
