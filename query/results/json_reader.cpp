// SPDX-License-Identifier: MIT
// Reading SPARQL 1.1 Query Results JSON.
#include <nlohmann/json.hpp>

#include "query/results/detail/reader_util.h"
#include "query/results/reader.h"

namespace rkg::query::results {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& message) {
  throw ResultsParseError("JSON results: " + message);
}

const std::string& stringMember(const json& obj, const char* key, const char* what) {
  auto it = obj.find(key);
  if (it == obj.end()) fail(std::string(what) + " has no \"" + key + "\"");
  if (!it->is_string()) fail(std::string(what) + ": \"" + key + "\" is not a string");
  return it->get_ref<const std::string&>();
}

Term readTerm(const json& t, const std::string& var) {
  std::string what = "binding of ?" + var;
  if (!t.is_object()) fail(what + " is not an object");
  const std::string& type = stringMember(t, "type", what.c_str());
  const std::string& value = stringMember(t, "value", what.c_str());
  if (type == "uri") return Term::iri(value);
  if (type == "bnode") return Term::blank(value);
  if (type == "literal" || type == "typed-literal") {
    auto lang = t.find("xml:lang");
    auto dt = t.find("datatype");
    if (lang != t.end()) {
      if (!lang->is_string()) fail(what + ": \"xml:lang\" is not a string");
      if (dt != t.end() &&
          !(dt->is_string() && dt->get_ref<const std::string&>() == storage::vocab::kRdfLangString))
        fail(what + ": a literal with both \"xml:lang\" and \"datatype\"");
      if (lang->get_ref<const std::string&>().empty()) fail(what + ": empty \"xml:lang\"");
      return Term::langLiteral(value, lang->get_ref<const std::string&>());
    }
    if (dt != t.end()) {
      if (!dt->is_string()) fail(what + ": \"datatype\" is not a string");
      if (dt->get_ref<const std::string&>() == storage::vocab::kRdfLangString)
        fail(what + ": rdf:langString without \"xml:lang\"");
      return Term::literal(value, dt->get_ref<const std::string&>());
    }
    if (type == "typed-literal") fail(what + ": typed-literal without \"datatype\"");
    return Term::literal(value);
  }
  fail(what + ": unsupported term type \"" + type + "\"");
}

}  // namespace

QueryResult readJsonResults(std::string_view text) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    unsigned line, column;
    detail::lineColumn(text, e.byte > 0 ? e.byte - 1 : 0, line, column);
    throw ResultsParseError("JSON results: " + std::string(e.what()), line, column);
  }
  if (!doc.is_object()) fail("the document is not an object");
  QueryResult result;
  if (auto head = doc.find("head"); head != doc.end()) {
    if (!head->is_object()) fail("\"head\" is not an object");
    if (auto vars = head->find("vars"); vars != head->end()) {
      if (!vars->is_array()) fail("\"head.vars\" is not an array");
      for (const json& v : *vars) {
        if (!v.is_string()) fail("a variable name is not a string");
        const std::string& name = v.get_ref<const std::string&>();
        if (result.table.column(name) >= 0) fail("variable ?" + name + " listed twice");
        result.table.variables.push_back(name);
      }
    }
    if (auto link = head->find("link"); link != head->end()) {
      if (!link->is_array()) fail("\"head.link\" is not an array");
      for (const json& l : *link) {
        if (!l.is_string()) fail("a link is not a string");
        result.links.push_back(l.get<std::string>());
      }
    }
  }
  if (auto b = doc.find("boolean"); b != doc.end()) {
    if (!b->is_boolean()) fail("\"boolean\" is not true or false");
    if (doc.contains("results")) fail("both \"boolean\" and \"results\"");
    result.boolean = b->get<bool>();
    return result;
  }
  auto results = doc.find("results");
  if (results == doc.end()) fail("neither \"results\" nor \"boolean\"");
  if (!results->is_object()) fail("\"results\" is not an object");
  auto bindings = results->find("bindings");
  if (bindings == results->end() || !bindings->is_array())
    fail("\"results.bindings\" is missing or not an array");
  if (auto ordered = results->find("ordered"); ordered != results->end() && ordered->is_boolean())
    result.ordered = ordered->get<bool>();
  ResultTable& table = result.table;
  table.rows.reserve(bindings->size());
  for (const json& b : *bindings) {
    if (!b.is_object()) fail("a solution is not an object");
    ResultRow& row = table.rows.emplace_back(table.variables.size());
    for (auto it = b.begin(); it != b.end(); ++it) {
      int col = table.column(it.key());
      if (col < 0) fail("a solution binds ?" + it.key() + ", which \"head.vars\" does not list");
      row[col] = readTerm(it.value(), it.key());
    }
  }
  return result;
}

}  // namespace rkg::query::results
