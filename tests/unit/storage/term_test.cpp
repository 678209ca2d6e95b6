// SPDX-License-Identifier: MIT
// Term construction and N-Triples formatting.
#include "storage/term.h"

#include <gtest/gtest.h>

using namespace rkg::storage;

TEST(Term, LiteralDefaultsToXsdString) {
  Term t = Term::literal("abc");
  EXPECT_TRUE(t.isSimpleLiteral());
  EXPECT_EQ(t.datatype, vocab::kXsdString);
  EXPECT_EQ(toNTriples(t), "\"abc\"");
}

TEST(Term, LanguageLiteralUsesLangString) {
  Term t = Term::langLiteral("chat", "fr");
  EXPECT_EQ(t.datatype, vocab::kRdfLangString);
  EXPECT_FALSE(t.isSimpleLiteral());
  EXPECT_EQ(toNTriples(t), "\"chat\"@fr");
}

TEST(Term, NTriplesEscapes) {
  EXPECT_EQ(toNTriples(Term::literal("a\"b\\c\nd\te\x01")), "\"a\\\"b\\\\c\\nd\\te\\u0001\"");
  EXPECT_EQ(toNTriples(Term::literal("5", vocab::kXsdInteger)),
            "\"5\"^^<http://www.w3.org/2001/XMLSchema#integer>");
  EXPECT_EQ(toNTriples(Term::iri("http://x/a b")), "<http://x/a\\u0020b>");
  EXPECT_EQ(toNTriples(Term::blank("b0")), "_:b0");
}

// The escaper tests eight bytes at a time, then single bytes: every byte value at every position
// of values shorter and longer than a block must come out as the N-Triples rules say.
namespace {

std::string hexEscape(unsigned char c) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  return std::string("\\u00") + kHex[c >> 4] + kHex[c & 0xf];
}

std::string literalEscape(unsigned char c) {
  switch (c) {
    case '"':
      return "\\\"";
    case '\\':
      return "\\\\";
    case '\n':
      return "\\n";
    case '\r':
      return "\\r";
    case '\t':
      return "\\t";
    case '\b':
      return "\\b";
    case '\f':
      return "\\f";
  }
  return c < 0x20 || c == 0x7f ? hexEscape(c) : std::string(1, static_cast<char>(c));
}

std::string iriEscape(unsigned char c) {
  return c <= 0x20 || std::string_view("<>\"{}|^`\\").find(static_cast<char>(c)) !=
                          std::string_view::npos
             ? hexEscape(c)
             : std::string(1, static_cast<char>(c));
}

}  // namespace

TEST(Term, NTriplesEscapesEveryByteAtAnyPosition) {
  const std::string base = "http://example.org/kgr#task_00007_\xc3\xa9_events";  // 43 bytes
  for (std::size_t len : {1u, 7u, 8u, 9u, 15u, 16u, 17u, 33u, 43u})
    for (std::size_t at = 0; at < len; ++at)
      for (int c = 0; c < 256; ++c) {
        const std::string v = base.substr(0, len);
        std::string w = v;
        w[at] = static_cast<char>(c);
        const auto u = static_cast<unsigned char>(c);
        std::string head = v.substr(0, at), tail = v.substr(at + 1);
        ASSERT_EQ(toNTriples(Term::literal(w)), "\"" + head + literalEscape(u) + tail + "\"")
            << len << " " << at << " " << c;
        ASSERT_EQ(toNTriples(Term::iri(w)), "<" + head + iriEscape(u) + tail + ">")
            << len << " " << at << " " << c;
      }
}

TEST(Term, EqualityIsExact) {
  EXPECT_NE(Term::literal("01", vocab::kXsdInteger), Term::literal("1", vocab::kXsdInteger));
  EXPECT_NE(Term::iri("x"), Term::blank("x"));
  EXPECT_EQ(Term::fromView(Term::langLiteral("a", "en").view()), Term::langLiteral("a", "en"));
}
