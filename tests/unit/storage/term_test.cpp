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

// The escaper tests bytes eight at a time: every position of a special byte in long and
// short values, UTF-8 around it, must still be escaped.
TEST(Term, NTriplesEscapesASpecialByteAtAnyPosition) {
  const std::string base = "abcdefgh\xc3\xa9ijklmnopqrstu";  // 23 bytes, one UTF-8 letter
  for (std::size_t len :
       {std::size_t{1}, std::size_t{7}, std::size_t{8}, std::size_t{9}, base.size()})
    for (std::size_t at = 0; at < len; ++at) {
      std::string v = base.substr(0, len);
      std::string lit = v, iri = v;
      lit[at] = '"';
      iri[at] = '>';
      std::string litWant = "\"" + v.substr(0, at) + "\\\"" + v.substr(at + 1) + "\"";
      std::string iriWant = "<" + v.substr(0, at) + "\\u003E" + v.substr(at + 1) + ">";
      EXPECT_EQ(toNTriples(Term::literal(lit)), litWant) << len << " " << at;
      EXPECT_EQ(toNTriples(Term::iri(iri)), iriWant) << len << " " << at;
    }
}

TEST(Term, EqualityIsExact) {
  EXPECT_NE(Term::literal("01", vocab::kXsdInteger), Term::literal("1", vocab::kXsdInteger));
  EXPECT_NE(Term::iri("x"), Term::blank("x"));
  EXPECT_EQ(Term::fromView(Term::langLiteral("a", "en").view()), Term::langLiteral("a", "en"));
}
