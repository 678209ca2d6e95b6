// SPDX-License-Identifier: MIT
// SPARQL 1.1 Query and Update parser: text -> AST (query/parse/ast.h).
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "query/parse/ast.h"

namespace rkg::query::parse {

/// A syntax error with the 1-based position of the offending token.
class ParseError : public std::runtime_error {
 public:
  ParseError(const std::string& message, unsigned line, unsigned column)
      : std::runtime_error("line " + std::to_string(line) + ", column " + std::to_string(column) +
                           ": " + message),
        line(line),
        column(column),
        detail(message) {}
  unsigned line;
  unsigned column;
  std::string detail;  // the message without the position
};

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
