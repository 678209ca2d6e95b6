// SPDX-License-Identifier: MIT
// Helpers that write SPARQL text: IRI references, string literals, prefixes, graph filters.
#pragma once

#include <string>
#include <string_view>

#include "executor/specify/specifier.h"

namespace rkg::executor::specify::detail {

/// `<iri>` with characters SPARQL forbids in IRI references escaped.
inline std::string iriRef(std::string_view iri) {
  std::string out = "<";
  for (char c : iri) {
    if (c == '<' || c == '>' || c == '"' || c == ' ' || c == '{' || c == '}' || c == '|' ||
        c == '\\' || c == '^' || c == '`') {
      static const char* hex = "0123456789ABCDEF";
      out += '%';
      out += hex[(static_cast<unsigned char>(c) >> 4) & 0xF];
      out += hex[static_cast<unsigned char>(c) & 0xF];
    } else {
      out += c;
    }
  }
  return out + ">";
}

/// A double-quoted SPARQL string literal.
inline std::string stringLiteral(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

/// PREFIX declarations for kgs, kgr, kb, sem, rdfs, owl.
inline std::string prefixes(const SpecifierConfig& c) {
  return "PREFIX kgs: " + iriRef(c.namespaces.kgs) + "\nPREFIX kgr: " + iriRef(c.namespaces.kgr) +
         "\nPREFIX kb: " + iriRef(c.kbNamespace) +
         "\nPREFIX sem: <http://semanticweb.cs.vu.nl/2009/11/sem/>"
         "\nPREFIX rdfs: <http://www.w3.org/2000/01/rdf-schema#>"
         "\nPREFIX owl: <http://www.w3.org/2002/07/owl#>\n";
}

/// Keeps ?g to the experience graphs.
inline std::string kbFilter(const SpecifierConfig& c) {
  return "FILTER(STRSTARTS(STR(?g), " + stringLiteral(c.knowledgePrefix) + "))";
}

}  // namespace rkg::executor::specify::detail
