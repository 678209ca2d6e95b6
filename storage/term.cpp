// SPDX-License-Identifier: MIT
// RDF term construction and N-Triples formatting.
#include "storage/term.h"

#include <array>
#include <cstdint>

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

namespace {

// Bytes that need an escape: in strings " \ and the controls (DEL too); in IRIREF every byte
// <= 0x20 and <>"{}|^`\. Everything else, UTF-8 included, is copied in runs.
constexpr std::array<std::uint8_t, 256> makeTable(std::string_view specials, int controlsUpTo) {
  std::array<std::uint8_t, 256> t{};
  for (int c = 0; c <= controlsUpTo; ++c) t[c] = 1;
  for (char c : specials) t[static_cast<unsigned char>(c)] = 1;
  return t;
}
constexpr auto kStringSpecial = makeTable("\"\\\x7f", 0x1f);
constexpr auto kIriSpecial = makeTable("<>\"{}|^`\\", 0x20);

void appendHexEscape(std::string& out, unsigned char c) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  const char buf[6] = {'\\', 'u', '0', '0', kHex[c >> 4], kHex[c & 0xf]};
  out.append(buf, 6);
}

/// Appends s[i..] up to the next special byte; returns that byte's index (or s.size()).
/// Eight bytes are tested per step with one branch (IRIs and strings rarely need an escape;
/// the byte-at-a-time loop was most of the N-Triples writer's time).
size_t copyRun(std::string& out, std::string_view s, size_t i,
               const std::array<std::uint8_t, 256>& t) {
  size_t j = i;
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  while (j + 8 <= s.size() && !(t[p[j]] | t[p[j + 1]] | t[p[j + 2]] | t[p[j + 3]] | t[p[j + 4]] |
                                t[p[j + 5]] | t[p[j + 6]] | t[p[j + 7]]))
    j += 8;
  while (j < s.size() && !t[p[j]]) ++j;
  out.append(s.data() + i, j - i);
  return j;
}

void appendIri(std::string& out, std::string_view iri) {
  out += '<';
  for (size_t i = copyRun(out, iri, 0, kIriSpecial); i < iri.size();
       i = copyRun(out, iri, i + 1, kIriSpecial))
    appendHexEscape(out, static_cast<unsigned char>(iri[i]));
  out += '>';
}

}  // namespace

void appendEscapedByte(std::string& out, unsigned char c) {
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
      appendHexEscape(out, c);
  }
}

void appendEscapedString(std::string& out, std::string_view s) {
  for (size_t i = copyRun(out, s, 0, kStringSpecial); i < s.size();
       i = copyRun(out, s, i + 1, kStringSpecial))
    appendEscapedByte(out, static_cast<unsigned char>(s[i]));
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
