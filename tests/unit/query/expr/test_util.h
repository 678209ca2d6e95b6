// SPDX-License-Identifier: MIT
// Literal builders shared by the expression tests.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "query/expr/value.h"

namespace rkg::query::expr::test {

namespace v = rkg::query::expr::vocab;

inline Term lit(std::string_view lex, std::string_view dt) { return Term::literal(lex, dt); }
inline Term str(std::string_view s) { return Term::literal(s); }
inline Term lang(std::string_view s, std::string_view tag) { return Term::langLiteral(s, tag); }
inline Term integer(std::string_view s) { return Term::literal(s, v::kXsdInteger); }
inline Term dec(std::string_view s) { return Term::literal(s, v::kXsdDecimal); }
inline Term dbl(std::string_view s) { return Term::literal(s, v::kXsdDouble); }
inline Term flt(std::string_view s) { return Term::literal(s, v::kXsdFloat); }
inline Term boolean(std::string_view s) { return Term::literal(s, v::kXsdBoolean); }
inline Term dateTime(std::string_view s) { return Term::literal(s, v::kXsdDateTime); }
inline Term xsd(std::string_view local, std::string_view lex) {
  return Term::literal(lex, std::string(v::kXsd) + std::string(local));
}
inline Term iri(std::string_view s) { return Term::iri(s); }
inline Term blank(std::string_view s) { return Term::blank(s); }

/// "lexical^^local-type" (or "lexical@lang", or "<iri>", "_:b") for compact assertions.
inline std::string show(const std::optional<Term>& t) {
  if (!t) return "ERROR";
  if (t->isIri()) return "<" + t->value + ">";
  if (t->isBlank()) return "_:" + t->value;
  if (!t->lang.empty()) return t->value + "@" + t->lang;
  std::string dt = t->datatype;
  if (dt.rfind(std::string(v::kXsd), 0) == 0) dt = dt.substr(v::kXsd.size());
  if (dt == "string") return "\"" + t->value + "\"";
  return t->value + "^^" + dt;
}

}  // namespace rkg::query::expr::test
