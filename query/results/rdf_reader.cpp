// SPDX-License-Identifier: MIT
// Result sets encoded in RDF with the DAWG result-set vocabulary (rs:).
#include <algorithm>
#include <cstdlib>
#include <map>

#include "query/results/reader.h"
#include "storage/rdf_syntax.h"

namespace rkg::query::results {

namespace {

constexpr std::string_view kRs = "http://www.w3.org/2001/sw/DataAccess/tests/result-set#";

bool isRs(const Term& t, std::string_view local) {
  return t.isIri() && t.value.size() == kRs.size() + local.size() &&
         t.value.compare(0, kRs.size(), kRs) == 0 &&
         t.value.compare(kRs.size(), local.size(), local) == 0;
}

[[noreturn]] void fail(const std::string& message) {
  throw ResultsParseError("RDF result set: " + message);
}

/// Subject key: kind and value (IRIs and blank nodes can be subjects).
using Key = std::pair<storage::TermKind, std::string>;
Key key(const Term& t) { return {t.kind, t.value}; }

}  // namespace

std::optional<QueryResult> resultSetFromTriples(const std::vector<Triple>& triples) {
  std::map<Key, std::vector<const Triple*>> bySubject;
  const Term* resultSet = nullptr;
  for (const Triple& t : triples) {
    bySubject[key(t[0])].push_back(&t);
    if (t[1].isIri() && t[1].value == storage::vocab::kRdfType && isRs(t[2], "ResultSet")) {
      if (resultSet && key(*resultSet) != key(t[0])) fail("more than one rs:ResultSet");
      resultSet = &t[0];
    }
  }
  if (!resultSet) return std::nullopt;

  QueryResult result;
  ResultTable& table = result.table;
  std::vector<const Term*> solutions;
  for (const Triple* t : bySubject[key(*resultSet)]) {
    const Term& p = (*t)[1];
    const Term& o = (*t)[2];
    if (isRs(p, "resultVariable")) {
      if (!o.isLiteral()) fail("rs:resultVariable is not a literal");
      if (table.column(o.value) < 0) table.variables.push_back(o.value);
    } else if (isRs(p, "boolean")) {
      if (!o.isLiteral() || (o.value != "true" && o.value != "false"))
        fail("rs:boolean is not true or false");
      result.boolean = o.value == "true";
    } else if (isRs(p, "solution")) {
      solutions.push_back(&o);
    }
  }
  if (result.boolean) {
    if (!solutions.empty()) fail("both rs:boolean and rs:solution");
    return result;
  }

  struct Indexed {
    long long index;
    std::size_t order;
    ResultRow row;
  };
  std::vector<Indexed> rows;
  bool anyIndex = false;
  for (const Term* s : solutions) {
    Indexed r{0, rows.size(), ResultRow(table.variables.size())};
    bool hasIndex = false;
    for (const Triple* t : bySubject[key(*s)]) {
      const Term& p = (*t)[1];
      const Term& o = (*t)[2];
      if (isRs(p, "index")) {
        char* end = nullptr;
        r.index = std::strtoll(o.value.c_str(), &end, 10);
        if (!o.isLiteral() || o.value.empty() || *end != '\0') fail("rs:index is not an integer");
        hasIndex = true;
      } else if (isRs(p, "binding")) {
        const Term* var = nullptr;
        const Term* value = nullptr;
        for (const Triple* b : bySubject[key(o)]) {
          if (isRs((*b)[1], "variable")) var = &(*b)[2];
          if (isRs((*b)[1], "value")) value = &(*b)[2];
        }
        if (!var || !var->isLiteral()) fail("an rs:binding without rs:variable");
        if (!value) fail("an rs:binding of ?" + var->value + " without rs:value");
        int col = table.column(var->value);
        if (col < 0) {
          // Some files omit rs:resultVariable for variables they bind: add the column.
          table.variables.push_back(var->value);
          for (Indexed& earlier : rows) earlier.row.emplace_back();
          r.row.emplace_back();
          col = static_cast<int>(table.variables.size()) - 1;
        }
        if (r.row[col] && *r.row[col] != *value) fail("?" + var->value + " bound twice");
        r.row[col] = *value;
      }
    }
    if (!rows.empty() && hasIndex != anyIndex) fail("rs:index on some solutions only");
    anyIndex = hasIndex;
    rows.push_back(std::move(r));
  }
  if (anyIndex) {
    std::stable_sort(rows.begin(), rows.end(),
                     [](const Indexed& a, const Indexed& b) { return a.index < b.index; });
    result.ordered = true;
  }
  table.rows.reserve(rows.size());
  for (Indexed& r : rows) {
    r.row.resize(table.variables.size());
    table.rows.push_back(std::move(r.row));
  }
  return result;
}

std::optional<QueryResult> readRdfResultSetFile(const std::string& path,
                                                const std::string& baseIri) {
  auto syntax = storage::syntaxFromExtension(path);
  if (!syntax) fail(path + ": not an RDF file name (.ttl .nt .nq .trig)");
  storage::ParseOptions options;
  options.syntax = *syntax;
  options.baseIri = baseIri.empty() ? fileIri(path) : baseIri;
  std::vector<Triple> triples;
  try {
    storage::parseFile(
        path, options,
        [&](const storage::TermView& s, const storage::TermView& p, const storage::TermView& o,
            const storage::TermView&) {
          triples.push_back({Term::fromView(s), Term::fromView(p), Term::fromView(o)});
        });
  } catch (const storage::SyntaxError& e) {
    throw ResultsParseError("RDF result set " + path + ": " + e.what(), e.line, e.column);
  } catch (const std::runtime_error& e) {
    throw ResultsParseError("RDF result set " + path + ": " + e.what());
  }
  return resultSetFromTriples(triples);
}

}  // namespace rkg::query::results
