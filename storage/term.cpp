// SPDX-License-Identifier: MIT
// RDF term construction and N-Triples formatting.
#include "storage/term.h"

namespace rkg::storage {

Term Term::iri(std::string_view iri) { return Term{TermKind::Iri, std::string(iri), {}, {}}; }

Term Term::blank(std::string_view label) {
  return Term{TermKind::Blank, std::string(label), {}, {}};
}

Term Term::literal(std::string_view lexical, std::string_view datatype) {
  return Term{TermKind::Literal,
              std::string(lexical),
              std::string(datatype.empty() ? vocab::kXsdString : datatype),
              {}};
}

Term Term::langLiteral(std::string_view lexical, std::string_view lang) {
  return Term{TermKind::Literal, std::string(lexical), std::string(vocab::kRdfLangString),
              std::string(lang)};
}

Term Term::fromView(TermView v) {
  Term t{v.kind, std::string(v.value), std::string(v.datatype), std::string(v.lang)};
  if (t.kind == TermKind::Literal && t.datatype.empty())
    t.datatype = t.lang.empty() ? vocab::kXsdString : vocab::kRdfLangString;
  return t;
}

void appendEscapedString(std::string& out, std::string_view s) {
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          static const char* hex = "0123456789ABCDEF";
          out += "\\u00";
          out += hex[(c >> 4) & 0xf];
          out += hex[c & 0xf];
        } else {
          out += c;
        }
    }
  }
}

static void appendIri(std::string& out, std::string_view iri) {
  out += '<';
  for (char c : iri) {
    unsigned char u = static_cast<unsigned char>(c);
    // Characters N-Triples forbids raw inside IRIREF are written as \u escapes.
    if (u <= 0x20 || c == '<' || c == '>' || c == '"' || c == '{' || c == '}' || c == '|' ||
        c == '^' || c == '`' || c == '\\') {
      static const char* hex = "0123456789ABCDEF";
      out += "\\u00";
      out += hex[(u >> 4) & 0xf];
      out += hex[u & 0xf];
    } else {
      out += c;
    }
  }
  out += '>';
}

void appendNTriples(std::string& out, TermView t) {
  switch (t.kind) {
    case TermKind::Iri:
      appendIri(out, t.value);
      break;
    case TermKind::Blank:
      out += "_:";
      out += t.value;
      break;
    case TermKind::Literal:
      out += '"';
      appendEscapedString(out, t.value);
      out += '"';
      if (!t.lang.empty()) {
        out += '@';
        out += t.lang;
      } else if (!t.datatype.empty() && t.datatype != vocab::kXsdString) {
        out += "^^";
        appendIri(out, t.datatype);
      }
      break;
  }
}

std::string toNTriples(TermView t) {
  std::string s;
  appendNTriples(s, t);
  return s;
}

}  // namespace rkg::storage
