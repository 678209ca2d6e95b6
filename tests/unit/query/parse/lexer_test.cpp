// SPDX-License-Identifier: MIT
// Tokenizer tests: token kinds, decoded values and positions.
#include <gtest/gtest.h>

#include <vector>

#include "query/parse/detail/lexer.h"

using namespace rkg::query::parse;
using rkg::query::ParseError;

namespace {

std::vector<Token> lexAll(std::string_view text) {
  Lexer lex(text);
  std::vector<Token> out;
  for (;;) {
    Token t;
    lex.next(t);
    if (t.kind == TokenKind::Eof) break;
    out.push_back(t);
  }
  return out;
}

TEST(Lexer, PunctuationAndOperators) {
  auto t = lexAll("{ } ( ] [ ) ; , . * / = != < > <= >= && || ! ^ ^^ | ?");
  std::vector<TokenKind> expected{
      TokenKind::LBrace,       TokenKind::RBrace,     TokenKind::LParen,    TokenKind::RBracket,
      TokenKind::LBracket,     TokenKind::RParen,     TokenKind::Semicolon, TokenKind::Comma,
      TokenKind::Dot,          TokenKind::Star,       TokenKind::Slash,     TokenKind::Equal,
      TokenKind::NotEqual,     TokenKind::Less,       TokenKind::Greater,   TokenKind::LessEqual,
      TokenKind::GreaterEqual, TokenKind::AndAnd,     TokenKind::OrOr,      TokenKind::Bang,
      TokenKind::Caret,        TokenKind::CaretCaret, TokenKind::Pipe,      TokenKind::Question};
  ASSERT_EQ(t.size(), expected.size());
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(t[i].kind, expected[i]) << i;
}

TEST(Lexer, AnonAndNilAllowWhitespace) {
  auto t = lexAll("[ \n ] (\t)");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].kind, TokenKind::Anon);
  EXPECT_EQ(t[1].kind, TokenKind::Nil);
}

TEST(Lexer, IriVersusLessThan) {
  auto t = lexAll("<http://a/b> ?x < 3 ?y<=?z");
  ASSERT_EQ(t.size(), 7u);
  EXPECT_EQ(t[0].kind, TokenKind::IriRef);
  EXPECT_EQ(t[0].value, "http://a/b");
  EXPECT_EQ(t[2].kind, TokenKind::Less);
  EXPECT_EQ(t[5].kind, TokenKind::LessEqual);
}

TEST(Lexer, IriCodepointEscapes) {
  auto t = lexAll("<http://a/\\u00E9>");
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0].value, "http://a/\xC3\xA9");
}

TEST(Lexer, NumbersKeepTheirText) {
  auto t = lexAll("01 1.50 .5 1e3 1.E-2 +7 -0.0 1.");
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[0].kind, TokenKind::Integer);
  EXPECT_EQ(t[0].text, "01");
  EXPECT_EQ(t[1].kind, TokenKind::Decimal);
  EXPECT_EQ(t[1].text, "1.50");
  EXPECT_EQ(t[2].kind, TokenKind::Decimal);
  EXPECT_EQ(t[3].kind, TokenKind::Double);
  EXPECT_EQ(t[4].kind, TokenKind::Double);
  EXPECT_EQ(t[4].text, "1.E-2");
  EXPECT_EQ(t[5].kind, TokenKind::Integer);
  EXPECT_TRUE(t[5].signedNumber);
  EXPECT_EQ(t[5].text, "+7");
  EXPECT_EQ(t[6].text, "-0.0");
  EXPECT_EQ(t[7].kind, TokenKind::Integer);  // "1." is the integer 1 then '.'
  EXPECT_EQ(t[8].kind, TokenKind::Dot);
}

TEST(Lexer, StringsAndEscapes) {
  auto t = lexAll(R"('a\tb' "q\"q" '''x'y
z''' """a""""  "\u00e9\U0001F600")");
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t[0].value, "a\tb");
  EXPECT_EQ(t[1].value, "q\"q");
  EXPECT_EQ(t[2].value, "x'y\nz");
  EXPECT_EQ(t[3].value, "a\"");
  EXPECT_EQ(t[4].value, "\xC3\xA9\xF0\x9F\x98\x80");
}

TEST(Lexer, BadStrings) {
  EXPECT_THROW(lexAll("\"abc"), ParseError);
  EXPECT_THROW(lexAll("\"a\nb\""), ParseError);
  EXPECT_THROW(lexAll(R"("\q")"), ParseError);
  EXPECT_THROW(lexAll(R"("\uD800")"), ParseError);
  EXPECT_THROW(lexAll(R"("\U00110000")"), ParseError);
}

TEST(Lexer, NamesVariablesLabels) {
  auto t = lexAll("SELECT ?x $y _:b1 ex:a:b\\.c :x ex: @en-GB a");
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(t[0].kind, TokenKind::Name);
  EXPECT_EQ(t[1].kind, TokenKind::Var);
  EXPECT_EQ(t[1].value, "x");
  EXPECT_EQ(t[2].value, "y");
  EXPECT_EQ(t[3].kind, TokenKind::BlankLabel);
  EXPECT_EQ(t[3].value, "b1");
  EXPECT_EQ(t[4].kind, TokenKind::PNameLn);
  EXPECT_EQ(t[4].value, "ex");
  EXPECT_EQ(t[4].local, "a:b.c");
  EXPECT_EQ(t[5].kind, TokenKind::PNameLn);
  EXPECT_EQ(t[5].value, "");
  EXPECT_EQ(t[6].kind, TokenKind::PNameNs);
  EXPECT_EQ(t[7].kind, TokenKind::LangTag);
  EXPECT_EQ(t[7].value, "en-GB");
  EXPECT_EQ(t[8].text, "a");
}

TEST(Lexer, LocalNameCannotEndWithDot) {
  auto t = lexAll("ex:a.b. ?x");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].local, "a.b");
  EXPECT_EQ(t[1].kind, TokenKind::Dot);
}

TEST(Lexer, PositionsCountLinesAndCodepoints) {
  Lexer lex("# comment\n  \"\xC3\xA9\" ?x");
  Token t;
  lex.next(t);
  EXPECT_EQ(t.line, 2u);
  EXPECT_EQ(columnOf("# comment\n  \"\xC3\xA9\" ?x", t.lineStart, t.offset), 3u);
  lex.next(t);
  EXPECT_EQ(columnOf("# comment\n  \"\xC3\xA9\" ?x", t.lineStart, t.offset), 7u);
}

}  // namespace
