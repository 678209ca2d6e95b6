// SPDX-License-Identifier: MIT
// Comparing query results as the W3C SPARQL test suites require.
#pragma once

#include <cstddef>
#include <string>

#include "query/results/format.h"
#include "query/results/table.h"

namespace rkg::query::results {

struct CompareOptions {
  /// Solutions as a sequence (ORDER BY queries) instead of a bag.
  bool ordered = false;
  /// Numeric literals of the same datatype compare by value ("1.0e6" and "1.0E6" as
  /// xsd:double, "01" and "1" as xsd:integer): the lexical forms the W3C results files
  /// abbreviate. Datatypes still compare exactly (xsd:int 1 is not xsd:integer 1). Off by
  /// default: terms compare exactly, lexical form included.
  bool numericByValue = false;
  /// Compare both tables through csvProjection(): what survives a CSV round trip.
  bool csv = false;
  /// Upper bound on the blank-node matching search (candidate trials); past it the tables
  /// are reported as different, with a reason saying so.
  std::size_t searchBudget = 10'000'000;
};

/// The options a W3C test whose expected file is in `expectedFormat` needs: CSV compares
/// through the CSV projection; TSV compares numbers by value (its files abbreviate numbers
/// and may respell them, e.g. 1.0e6 for "1.0E6"^^xsd:double); JSON and XML compare terms
/// exactly.
CompareOptions compareOptionsFor(Format expectedFormat, bool ordered);

/// What reading back a CSV serialization of `table` gives: IRIs and literals become simple
/// literals of their IRI or lexical form, blank nodes stay blank nodes, unbound stays unbound.
ResultTable csvProjection(const ResultTable& table);

/// Whether `actual` has the same solutions as `expected`: the same variables (in any order),
/// the same solutions as a bag (or, when ordered, in the same sequence), literals compared as
/// terms (language tags case-insensitively), and blank nodes matched by a consistent
/// bijection of labels over the whole result. On a difference, `why` (when not null) gets
/// the first difference found.
bool equivalent(const ResultTable& expected, const ResultTable& actual, bool ordered,
                std::string* why);
bool equivalent(const ResultTable& expected, const ResultTable& actual,
                const CompareOptions& options, std::string* why);
/// As above; two ASK answers compare by their boolean, an ASK answer never equals a table.
bool equivalent(const QueryResult& expected, const QueryResult& actual,
                const CompareOptions& options, std::string* why);

}  // namespace rkg::query::results
