// SPDX-License-Identifier: MIT
// Materialised query results: a table of optional terms (SELECT) or a boolean (ASK).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "storage/term.h"

namespace rkg::query::results {

using storage::Term;
using storage::TermView;

/// One solution: one entry per variable of the table, nullopt where the variable is unbound.
using ResultRow = std::vector<std::optional<Term>>;

/// The solutions of a SELECT query. Variable names carry no leading '?'.
struct ResultTable {
  std::vector<std::string> variables;
  std::vector<ResultRow> rows;

  /// The column of `name`, or -1.
  int column(std::string_view name) const;
  bool operator==(const ResultTable&) const = default;
};

/// What a results document holds: a table, or the boolean of an ASK query.
struct QueryResult {
  ResultTable table;
  std::optional<bool> boolean;  ///< set for ASK results; the table is then empty
  /// The head's link hrefs (XML <link href>, JSON "link"), in document order.
  std::vector<std::string> links;
  /// The document said its rows are ordered (XML results@ordered, rs:index in RDF result sets).
  bool ordered = false;

  bool isBoolean() const { return boolean.has_value(); }
  bool operator==(const QueryResult&) const = default;
};

/// Renders one row as "?x=<iri> ?y=UNDEF ..." for messages.
std::string describeRow(const ResultTable& table, const ResultRow& row);

}  // namespace rkg::query::results
