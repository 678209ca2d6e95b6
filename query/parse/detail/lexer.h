// SPDX-License-Identifier: MIT
// Internal: the SPARQL 1.1 tokenizer (grammar §19.8, terminals [139]-[173]). Works on a
// string_view; tokens point into the text unless they needed unescaping.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "query/parse/parser.h"

namespace rkg::query::parse {

enum class TokenKind : std::uint8_t {
  Eof,
  IriRef,      // value: the IRI between <>, \u escapes decoded, not yet resolved
  PNameNs,     // value: the prefix (without ':')
  PNameLn,     // value: the prefix; local: the local name with \-escapes removed
  BlankLabel,  // value: the label without "_:"
  Var,         // value: the name without ?/$
  LangTag,     // value: the tag without '@'
  Integer,     // text: lexical form incl. a sign if signed
  Decimal,
  Double,
  String,  // value: the decoded string
  Name,    // a bare word: keyword, built-in name, 'a', true/false
  Anon,    // [ ]
  Nil,     // ( )
  LBrace,
  RBrace,
  LParen,
  RParen,
  LBracket,
  RBracket,
  Semicolon,
  Comma,
  Dot,
  Plus,
  Minus,
  Star,
  Slash,
  Equal,
  NotEqual,
  Less,
  Greater,
  LessEqual,
  GreaterEqual,
  AndAnd,
  OrOr,
  Bang,
  Caret,
  CaretCaret,
  Pipe,
  Question,
};

struct Token {
  TokenKind kind = TokenKind::Eof;
  bool signedNumber = false;  // Integer/Decimal/Double written with a leading + or -
  unsigned line = 1;
  std::size_t offset = 0;     // byte offset of the token in the text
  std::size_t lineStart = 0;  // byte offset of the token's line
  std::string_view text;      // the raw token text
  std::string value;          // decoded value (see TokenKind)
  std::string local;          // PNameLn local part
};

/// Describes a token kind for error messages ("'{'", "an IRI", ...).
std::string_view describe(TokenKind kind);

class Lexer {
 public:
  explicit Lexer(std::string_view text);
  /// Reads the next token into `tok` (reusing its buffers). Throws ParseError on bad input.
  void next(Token& tok);
  std::string_view source() const { return text_; }

 private:
  [[noreturn]] void fail(const std::string& msg) const;
  void skipSpaceAndComments();
  void lexIri(Token& tok);
  void lexString(Token& tok);
  void lexNumber(Token& tok, std::size_t start);
  void lexVar(Token& tok);
  void lexBlankLabel(Token& tok);
  void lexPrefixedNameOrWord(Token& tok);
  bool lexLocalName(Token& tok);
  void appendCodepointEscape(std::string& out, int digits);
  char peekc(std::size_t ahead = 0) const {
    return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  unsigned line_ = 1;
  std::size_t lineStart_ = 0;
};

/// The 1-based column (in code points) of byte `offset` on the line starting at `lineStart`.
unsigned columnOf(std::string_view text, std::size_t lineStart, std::size_t offset);

/// Decodes one UTF-8 sequence at s[i]; returns the code point and sets `len` (0 if invalid).
char32_t decodeUtf8(std::string_view s, std::size_t i, std::size_t& len);
void appendUtf8(std::string& out, char32_t cp);

}  // namespace rkg::query::parse
