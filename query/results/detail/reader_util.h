// SPDX-License-Identifier: MIT
// Helpers shared by the results readers (internal).
#pragma once

#include <string>
#include <string_view>

#include "query/results/reader.h"

namespace rkg::query::results::detail {

/// Line and column (1-based) of byte `offset` in `text`.
inline void lineColumn(std::string_view text, std::size_t offset, unsigned& line,
                       unsigned& column) {
  line = 1;
  column = 1;
  if (offset > text.size()) offset = text.size();
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
      ++column;
    }
  }
}

/// Appends code point `cp` as UTF-8; false for surrogates and values past U+10FFFF.
inline bool appendUtf8(std::string& out, char32_t cp) {
  if (cp >= 0xD800 && cp <= 0xDFFF) return false;
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp <= 0x10FFFF) {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    return false;
  }
  return true;
}

/// A CSV/TSV table that is the writers' encoding of an ASK answer becomes a boolean.
inline void detectAskTable(QueryResult& r) {
  const ResultTable& t = r.table;
  if (t.variables.size() != 1 || t.variables[0] != "_askResult" || t.rows.size() != 1) return;
  const auto& v = t.rows[0][0];
  if (!v || !v->isLiteral() || (v->value != "true" && v->value != "false")) return;
  r.boolean = v->value == "true";
  r.table = ResultTable{};
}

}  // namespace rkg::query::results::detail
