// SPDX-License-Identifier: MIT
// RDF 1.1 terms: IRIs, blank nodes and literals, as owning values and as cheap views.
#pragma once

#include <compare>
#include <cstdint>
#include <string>
#include <string_view>

namespace rkg::storage {

/// The three kinds of RDF 1.1 term.
enum class TermKind : std::uint8_t { Iri = 0, Blank = 1, Literal = 2 };

namespace vocab {
inline constexpr std::string_view kXsd = "http://www.w3.org/2001/XMLSchema#";
inline constexpr std::string_view kRdf = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
inline constexpr std::string_view kXsdString = "http://www.w3.org/2001/XMLSchema#string";
inline constexpr std::string_view kXsdInteger = "http://www.w3.org/2001/XMLSchema#integer";
inline constexpr std::string_view kXsdDecimal = "http://www.w3.org/2001/XMLSchema#decimal";
inline constexpr std::string_view kXsdDouble = "http://www.w3.org/2001/XMLSchema#double";
inline constexpr std::string_view kXsdBoolean = "http://www.w3.org/2001/XMLSchema#boolean";
inline constexpr std::string_view kXsdDateTime = "http://www.w3.org/2001/XMLSchema#dateTime";
inline constexpr std::string_view kRdfLangString =
    "http://www.w3.org/1999/02/22-rdf-syntax-ns#langString";
inline constexpr std::string_view kRdfType = "http://www.w3.org/1999/02/22-rdf-syntax-ns#type";
}  // namespace vocab

/// A non-owning view of a term. For literals `datatype` is always set (xsd:string for simple
/// literals, rdf:langString when `lang` is not empty); for IRIs and blank nodes both are empty.
/// A blank node's `value` is its label without the leading "_:".
struct TermView {
  TermKind kind = TermKind::Iri;
  std::string_view value;
  std::string_view datatype;
  std::string_view lang;

  bool isIri() const { return kind == TermKind::Iri; }
  bool isBlank() const { return kind == TermKind::Blank; }
  bool isLiteral() const { return kind == TermKind::Literal; }
  bool operator==(const TermView&) const = default;
};

/// An owning RDF term. Terms keep their lexical form exactly as written.
struct Term {
  TermKind kind = TermKind::Iri;
  std::string value;
  std::string datatype;
  std::string lang;

  static Term iri(std::string_view iri);
  static Term blank(std::string_view label);
  /// A literal with a datatype IRI; an empty datatype means xsd:string.
  static Term literal(std::string_view lexical, std::string_view datatype = {});
  static Term langLiteral(std::string_view lexical, std::string_view lang);
  static Term fromView(TermView v);

  TermView view() const { return {kind, value, datatype, lang}; }
  bool isIri() const { return kind == TermKind::Iri; }
  bool isBlank() const { return kind == TermKind::Blank; }
  bool isLiteral() const { return kind == TermKind::Literal; }
  /// A literal whose datatype is xsd:string (written without datatype or language).
  bool isSimpleLiteral() const {
    return isLiteral() && lang.empty() && datatype == vocab::kXsdString;
  }

  bool operator==(const Term&) const = default;
  auto operator<=>(const Term&) const = default;
};

/// Appends the N-Triples form of `t` (IRIs in <>, "_:" labels, escaped literals with
/// "^^<dt>" unless xsd:string, "@lang" for language-tagged strings).
void appendNTriples(std::string& out, TermView t);
std::string toNTriples(TermView t);
inline std::string toNTriples(const Term& t) { return toNTriples(t.view()); }

/// Escapes a literal's lexical form for N-Triples/Turtle double-quoted strings.
void appendEscapedString(std::string& out, std::string_view s);
/// Appends the escape of one ASCII byte that a double-quoted N-Triples, Turtle or JSON string
/// cannot hold as it is: \" \\ \n \r \t \b \f, any other as \u00XX. The one escaping
/// routine of strings: appendEscapedString and the JSON results writer use it.
void appendEscapedByte(std::string& out, unsigned char c);

}  // namespace rkg::storage
