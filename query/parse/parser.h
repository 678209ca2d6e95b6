// SPDX-License-Identifier: MIT
// SPARQL 1.1 Query and Update parser: text -> AST (query/parse/ast.h).
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "query/error.h"
#include "query/parse/ast.h"

namespace rkg::query::parse {

// The old spelling, until server/ names rkg::query::ParseError (query/error.h).
using query::ParseError;

struct Options {
  /// The base IRI relative IRIs resolve against before any BASE (empty: relative IRIs are
  /// resolved only against a BASE in the text, else kept as written).
  std::string baseIri;
  /// Prefixes known before the prologue (prefix without ':', namespace IRI).
  std::vector<std::pair<std::string, std::string>> prefixes;
};

/// Parses a SPARQL 1.1 query (Query production [2]); throws ParseError.
ast::Query parseQuery(std::string_view text, const Options& options = {});

/// Parses a SPARQL 1.1 update request (Update production [29]); throws ParseError.
ast::Update parseUpdate(std::string_view text, const Options& options = {});

}  // namespace rkg::query::parse
