// SPDX-License-Identifier: MIT
// Reading the SPARQL Query Results XML Format with expat.
#include <expat.h>

#include <cstring>
#include <limits>

#include "query/results/detail/reader_util.h"
#include "query/results/reader.h"

namespace rkg::query::results {

namespace {

constexpr std::string_view kResultsNs = "http://www.w3.org/2005/sparql-results#";
constexpr std::string_view kXmlNs = "http://www.w3.org/XML/1998/namespace";
constexpr char kSep = '\x01';

enum class El {
  Other,
  Sparql,
  Head,
  Variable,
  Link,
  Results,
  Result,
  Binding,
  Uri,
  Bnode,
  Literal,
  Boolean
};

El element(std::string_view name, bool& foreign) {
  std::string_view local = name;
  foreign = false;
  if (std::size_t sep = name.find(kSep); sep != std::string_view::npos) {
    if (name.substr(0, sep) != kResultsNs) foreign = true;
    local = name.substr(sep + 1);
  }
  if (foreign) return El::Other;
  if (local == "sparql") return El::Sparql;
  if (local == "head") return El::Head;
  if (local == "variable") return El::Variable;
  if (local == "link") return El::Link;
  if (local == "results") return El::Results;
  if (local == "result") return El::Result;
  if (local == "binding") return El::Binding;
  if (local == "uri") return El::Uri;
  if (local == "bnode") return El::Bnode;
  if (local == "literal") return El::Literal;
  if (local == "boolean") return El::Boolean;
  return El::Other;
}

std::string_view trimXmlSpace(std::string_view s) {
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

struct State {
  XML_Parser parser = nullptr;
  QueryResult result;
  std::vector<El> stack;
  std::string error;
  std::string text;  ///< character data of the current uri/bnode/literal/boolean
  bool capturing = false;
  int currentColumn = -1;  ///< column of the open <binding>
  bool bound = false;      ///< the open <binding> already holds a term
  std::string datatype, lang;
  bool sawResults = false, sawBoolean = false;

  void fail(std::string message) {
    if (error.empty()) error = std::move(message);
    XML_StopParser(parser, XML_FALSE);
  }

  const char* attribute(const XML_Char** attrs, std::string_view name) {
    for (int i = 0; attrs[i]; i += 2)
      if (name == attrs[i]) return attrs[i + 1];
    return nullptr;
  }

  El parent() const { return stack.empty() ? El::Other : stack.back(); }

  void start(const XML_Char* rawName, const XML_Char** attrs) {
    if (!error.empty()) return;
    bool foreign;
    El el = element(rawName, foreign);
    El up = parent();
    if (capturing) return fail(std::string("unexpected element inside a term: ") + rawName);
    if (stack.empty() && el != El::Sparql) return fail("the root element is not <sparql>");
    if (el == El::Other) {
      // Unknown elements are tolerated only as extensions outside the results.
      if (up == El::Result || up == El::Binding || up == El::Results)
        return fail(std::string("unexpected element ") + rawName);
      stack.push_back(el);
      return;
    }
    auto expectParent = [&](El p, const char* what) {
      if (up != p) {
        fail(std::string("<") + what + "> in the wrong place");
        return false;
      }
      return true;
    };
    switch (el) {
      case El::Sparql:
        if (!stack.empty()) return fail("nested <sparql>");
        break;
      case El::Head:
        if (!expectParent(El::Sparql, "head")) return;
        break;
      case El::Variable: {
        if (!expectParent(El::Head, "variable")) return;
        const char* name = attribute(attrs, "name");
        if (!name) return fail("<variable> without name");
        if (result.table.column(name) >= 0)
          return fail(std::string("variable ?") + name + " listed twice");
        result.table.variables.emplace_back(name);
        break;
      }
      case El::Link: {
        if (!expectParent(El::Head, "link")) return;
        const char* href = attribute(attrs, "href");
        if (!href) return fail("<link> without href");
        result.links.emplace_back(href);
        break;
      }
      case El::Results: {
        if (!expectParent(El::Sparql, "results")) return;
        if (sawResults || sawBoolean) return fail("a second <results> or <boolean>");
        sawResults = true;
        if (const char* ordered = attribute(attrs, "ordered"))
          result.ordered = std::strcmp(ordered, "true") == 0;
        break;
      }
      case El::Result:
        if (!expectParent(El::Results, "result")) return;
        result.table.rows.emplace_back(result.table.variables.size());
        break;
      case El::Binding: {
        if (!expectParent(El::Result, "binding")) return;
        const char* name = attribute(attrs, "name");
        if (!name) return fail("<binding> without name");
        currentColumn = result.table.column(name);
        if (currentColumn < 0)
          return fail(std::string("a binding of ?") + name + ", which <head> does not list");
        if (result.table.rows.back()[currentColumn])
          return fail(std::string("?") + name + " bound twice in one result");
        bound = false;
        break;
      }
      case El::Uri:
      case El::Bnode:
      case El::Literal:
        if (!expectParent(El::Binding, "uri/bnode/literal")) return;
        if (bound) return fail("a <binding> with more than one term");
        capturing = true;
        text.clear();
        datatype.clear();
        lang.clear();
        if (el == El::Literal) {
          for (int i = 0; attrs[i]; i += 2) {
            std::string_view an = attrs[i];
            if (an == "datatype") {
              datatype = attrs[i + 1];
            } else if (an.size() > kXmlNs.size() && an.substr(0, kXmlNs.size()) == kXmlNs &&
                       an[kXmlNs.size()] == kSep && an.substr(kXmlNs.size() + 1) == "lang") {
              lang = attrs[i + 1];
            }
          }
        }
        break;
      case El::Boolean:
        if (!expectParent(El::Sparql, "boolean")) return;
        if (sawResults || sawBoolean) return fail("a second <results> or <boolean>");
        sawBoolean = true;
        capturing = true;
        text.clear();
        break;
      case El::Other:
        break;
    }
    stack.push_back(el);
  }

  void end() {
    if (!error.empty() || stack.empty()) return;
    El el = stack.back();
    stack.pop_back();
    switch (el) {
      case El::Uri:
        result.table.rows.back()[currentColumn] = Term::iri(trimXmlSpace(text));
        bound = true;
        break;
      case El::Bnode:
        result.table.rows.back()[currentColumn] = Term::blank(trimXmlSpace(text));
        bound = true;
        break;
      case El::Literal:
        if (!lang.empty())
          result.table.rows.back()[currentColumn] = Term::langLiteral(text, lang);
        else if (datatype == storage::vocab::kRdfLangString)
          return fail("an rdf:langString <literal> without xml:lang");
        else
          result.table.rows.back()[currentColumn] = Term::literal(text, datatype);
        bound = true;
        break;
      case El::Boolean: {
        std::string_view v = trimXmlSpace(text);
        if (v == "true")
          result.boolean = true;
        else if (v == "false")
          result.boolean = false;
        else
          return fail("<boolean> is neither true nor false");
        break;
      }
      case El::Binding:
        if (!bound) return fail("an empty <binding>");
        currentColumn = -1;
        break;
      default:
        break;
    }
    if (el == El::Uri || el == El::Bnode || el == El::Literal || el == El::Boolean)
      capturing = false;
  }

  void characters(const XML_Char* s, int len) {
    if (!error.empty()) return;
    if (capturing) {
      text.append(s, static_cast<std::size_t>(len));
      return;
    }
    El up = parent();
    if (up == El::Result || up == El::Binding || up == El::Results || up == El::Head) {
      if (!trimXmlSpace(std::string_view(s, static_cast<std::size_t>(len))).empty())
        fail("unexpected text in <" +
             std::string(up == El::Result    ? "result"
                         : up == El::Binding ? "binding"
                         : up == El::Results ? "results"
                                             : "head") +
             ">");
    }
  }
};

void XMLCALL onStart(void* data, const XML_Char* name, const XML_Char** attrs) {
  static_cast<State*>(data)->start(name, attrs);
}
void XMLCALL onEnd(void* data, const XML_Char*) { static_cast<State*>(data)->end(); }
void XMLCALL onText(void* data, const XML_Char* s, int len) {
  static_cast<State*>(data)->characters(s, len);
}

struct ParserGuard {
  XML_Parser p;
  ~ParserGuard() { XML_ParserFree(p); }
};

}  // namespace

QueryResult readXmlResults(std::string_view text) {
  State st;
  st.parser = XML_ParserCreateNS("UTF-8", kSep);
  if (!st.parser) throw ResultsParseError("XML results: cannot create an XML parser");
  ParserGuard guard{st.parser};
  XML_SetUserData(st.parser, &st);
  XML_SetElementHandler(st.parser, onStart, onEnd);
  XML_SetCharacterDataHandler(st.parser, onText);

  // Feed in pieces: XML_Parse takes an int length.
  constexpr std::size_t kPiece = 1 << 26;
  std::size_t pos = 0;
  do {
    std::size_t n = std::min(kPiece, text.size() - pos);
    bool last = pos + n == text.size();
    if (XML_Parse(st.parser, text.data() + pos, static_cast<int>(n), last) == XML_STATUS_ERROR) {
      unsigned line = static_cast<unsigned>(XML_GetCurrentLineNumber(st.parser));
      unsigned column = static_cast<unsigned>(XML_GetCurrentColumnNumber(st.parser)) + 1;
      std::string message =
          st.error.empty() ? XML_ErrorString(XML_GetErrorCode(st.parser)) : st.error;
      throw ResultsParseError("XML results: " + message, line, column);
    }
    pos += n;
  } while (pos < text.size());
  if (!st.sawResults && !st.sawBoolean)
    throw ResultsParseError("XML results: neither <results> nor <boolean>");
  return std::move(st.result);
}

}  // namespace rkg::query::results
