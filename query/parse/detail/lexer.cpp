// SPDX-License-Identifier: MIT
// The SPARQL 1.1 tokenizer.
#include "query/parse/detail/lexer.h"

namespace rkg::query::parse {

namespace {

bool isAsciiAlpha(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isHex(char c) { return isDigit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F'); }
int hexValue(char c) {
  if (isDigit(c)) return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return c - 'A' + 10;
}

// [164] PN_CHARS_BASE
bool isPnCharsBase(char32_t c) {
  if (c < 0x80) return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
  return (c >= 0xC0 && c <= 0xD6) || (c >= 0xD8 && c <= 0xF6) || (c >= 0xF8 && c <= 0x2FF) ||
         (c >= 0x370 && c <= 0x37D) || (c >= 0x37F && c <= 0x1FFF) ||
         (c >= 0x200C && c <= 0x200D) || (c >= 0x2070 && c <= 0x218F) ||
         (c >= 0x2C00 && c <= 0x2FEF) || (c >= 0x3001 && c <= 0xD7FF) ||
         (c >= 0xF900 && c <= 0xFDCF) || (c >= 0xFDF0 && c <= 0xFFFD) ||
         (c >= 0x10000 && c <= 0xEFFFF);
}
// [165] PN_CHARS_U
bool isPnCharsU(char32_t c) { return c == '_' || isPnCharsBase(c); }
// [166] VARNAME continuation characters
bool isVarNameChar(char32_t c) {
  return isPnCharsU(c) || (c >= '0' && c <= '9') || c == 0xB7 || (c >= 0x300 && c <= 0x36F) ||
         (c >= 0x203F && c <= 0x2040);
}
// [167] PN_CHARS
bool isPnChars(char32_t c) { return c == '-' || isVarNameChar(c); }

bool isLocalEscapable(char c) {
  switch (c) {
    case '_':
    case '~':
    case '.':
    case '-':
    case '!':
    case '$':
    case '&':
    case '\'':
    case '(':
    case ')':
    case '*':
    case '+':
    case ',':
    case ';':
    case '=':
    case '/':
    case '?':
    case '#':
    case '@':
    case '%':
      return true;
    default:
      return false;
  }
}

}  // namespace

char32_t decodeUtf8(std::string_view s, std::size_t i, std::size_t& len) {
  auto b = static_cast<unsigned char>(s[i]);
  if (b < 0x80) {
    len = 1;
    return b;
  }
  std::size_t n;
  char32_t cp;
  if ((b & 0xE0) == 0xC0) {
    n = 2;
    cp = b & 0x1F;
  } else if ((b & 0xF0) == 0xE0) {
    n = 3;
    cp = b & 0x0F;
  } else if ((b & 0xF8) == 0xF0) {
    n = 4;
    cp = b & 0x07;
  } else {
    len = 0;
    return 0;
  }
  if (i + n > s.size()) {
    len = 0;
    return 0;
  }
  for (std::size_t k = 1; k < n; ++k) {
    auto c = static_cast<unsigned char>(s[i + k]);
    if ((c & 0xC0) != 0x80) {
      len = 0;
      return 0;
    }
    cp = (cp << 6) | (c & 0x3F);
  }
  static constexpr char32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
    len = 0;
    return 0;
  }
  len = n;
  return cp;
}

void appendUtf8(std::string& out, char32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

unsigned columnOf(std::string_view text, std::size_t lineStart, std::size_t offset) {
  unsigned col = 1;
  for (std::size_t i = lineStart; i < offset && i < text.size(); ++i)
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) ++col;
  return col;
}

std::string_view describe(TokenKind kind) {
  switch (kind) {
    case TokenKind::Eof:
      return "end of input";
    case TokenKind::IriRef:
      return "an IRI";
    case TokenKind::PNameNs:
      return "a prefix";
    case TokenKind::PNameLn:
      return "a prefixed name";
    case TokenKind::BlankLabel:
      return "a blank node label";
    case TokenKind::Var:
      return "a variable";
    case TokenKind::LangTag:
      return "a language tag";
    case TokenKind::Integer:
      return "an integer";
    case TokenKind::Decimal:
      return "a decimal";
    case TokenKind::Double:
      return "a double";
    case TokenKind::String:
      return "a string";
    case TokenKind::Name:
      return "a keyword";
    case TokenKind::Anon:
      return "'[]'";
    case TokenKind::Nil:
      return "'()'";
    case TokenKind::LBrace:
      return "'{'";
    case TokenKind::RBrace:
      return "'}'";
    case TokenKind::LParen:
      return "'('";
    case TokenKind::RParen:
      return "')'";
    case TokenKind::LBracket:
      return "'['";
    case TokenKind::RBracket:
      return "']'";
    case TokenKind::Semicolon:
      return "';'";
    case TokenKind::Comma:
      return "','";
    case TokenKind::Dot:
      return "'.'";
    case TokenKind::Plus:
      return "'+'";
    case TokenKind::Minus:
      return "'-'";
    case TokenKind::Star:
      return "'*'";
    case TokenKind::Slash:
      return "'/'";
    case TokenKind::Equal:
      return "'='";
    case TokenKind::NotEqual:
      return "'!='";
    case TokenKind::Less:
      return "'<'";
    case TokenKind::Greater:
      return "'>'";
    case TokenKind::LessEqual:
      return "'<='";
    case TokenKind::GreaterEqual:
      return "'>='";
    case TokenKind::AndAnd:
      return "'&&'";
    case TokenKind::OrOr:
      return "'||'";
    case TokenKind::Bang:
      return "'!'";
    case TokenKind::Caret:
      return "'^'";
    case TokenKind::CaretCaret:
      return "'^^'";
    case TokenKind::Pipe:
      return "'|'";
    case TokenKind::Question:
      return "'?'";
  }
  return "a token";
}

Lexer::Lexer(std::string_view text) : text_(text) {
  // A UTF-8 byte order mark is not part of the query.
  if (text_.size() >= 3 && text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = lineStart_ = 3;
}

void Lexer::fail(const std::string& msg) const {
  throw ParseError(msg, line_, columnOf(text_, lineStart_, pos_));
}

void Lexer::skipSpaceAndComments() {
  while (pos_ < text_.size()) {
    char c = text_[pos_];
    if (c == '\n') {
      ++pos_;
      ++line_;
      lineStart_ = pos_;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++pos_;
    } else if (c == '#') {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      break;
    }
  }
}

void Lexer::appendCodepointEscape(std::string& out, int digits) {
  // at pos_: 'u' or 'U' after the backslash
  char32_t cp = 0;
  for (int k = 1; k <= digits; ++k) {
    char h = peekc(static_cast<std::size_t>(k));
    if (!isHex(h)) fail("expected " + std::to_string(digits) + " hex digits after \\" + peekc());
    cp = (cp << 4) | static_cast<char32_t>(hexValue(h));
  }
  if (cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
    fail("\\u escape names no Unicode character (surrogate or out of range)");
  appendUtf8(out, cp);
  pos_ += static_cast<std::size_t>(digits) + 1;
}

void Lexer::next(Token& tok) {
  skipSpaceAndComments();
  tok.signedNumber = false;
  tok.line = line_;
  tok.offset = pos_;
  tok.lineStart = lineStart_;
  tok.value.clear();
  tok.local.clear();
  if (pos_ >= text_.size()) {
    tok.kind = TokenKind::Eof;
    tok.text = {};
    return;
  }
  std::size_t start = pos_;
  char c = text_[pos_];
  auto single = [&](TokenKind k, std::size_t n = 1) {
    tok.kind = k;
    pos_ += n;
    tok.text = text_.substr(start, n);
  };
  switch (c) {
    case '{':
      return single(TokenKind::LBrace);
    case '}':
      return single(TokenKind::RBrace);
    case ')':
      return single(TokenKind::RParen);
    case ']':
      return single(TokenKind::RBracket);
    case ';':
      return single(TokenKind::Semicolon);
    case ',':
      return single(TokenKind::Comma);
    case '*':
      return single(TokenKind::Star);
    case '/':
      return single(TokenKind::Slash);
    case '=':
      return single(TokenKind::Equal);
    case '(':
    case '[': {
      std::size_t save = pos_;
      unsigned saveLine = line_;
      std::size_t saveLineStart = lineStart_;
      ++pos_;
      skipSpaceAndComments();
      char close = c == '(' ? ')' : ']';
      if (peekc() == close) {
        ++pos_;
        tok.kind = c == '(' ? TokenKind::Nil : TokenKind::Anon;
        tok.text = text_.substr(start, pos_ - start);
        return;
      }
      pos_ = save;
      line_ = saveLine;
      lineStart_ = saveLineStart;
      return single(c == '(' ? TokenKind::LParen : TokenKind::LBracket);
    }
    case '.':
      if (isDigit(peekc(1))) return lexNumber(tok, start);
      return single(TokenKind::Dot);
    case '+':
    case '-':
      if (isDigit(peekc(1)) || (peekc(1) == '.' && isDigit(peekc(2)))) {
        tok.signedNumber = true;
        ++pos_;
        return lexNumber(tok, start);
      }
      return single(c == '+' ? TokenKind::Plus : TokenKind::Minus);
    case '!':
      if (peekc(1) == '=') return single(TokenKind::NotEqual, 2);
      return single(TokenKind::Bang);
    case '>':
      if (peekc(1) == '=') return single(TokenKind::GreaterEqual, 2);
      return single(TokenKind::Greater);
    case '<':
      return lexIri(tok);
    case '&':
      if (peekc(1) == '&') return single(TokenKind::AndAnd, 2);
      fail("unexpected '&' (did you mean '&&'?)");
    case '|':
      if (peekc(1) == '|') return single(TokenKind::OrOr, 2);
      return single(TokenKind::Pipe);
    case '^':
      if (peekc(1) == '^') return single(TokenKind::CaretCaret, 2);
      return single(TokenKind::Caret);
    case '?':
    case '$':
      return lexVar(tok);
    case '"':
    case '\'':
      return lexString(tok);
    case '@': {
      std::size_t i = pos_ + 1;
      if (!isAsciiAlpha(peekc(1))) fail("expected a language tag after '@'");
      while (i < text_.size() && isAsciiAlpha(text_[i])) ++i;
      while (i + 1 < text_.size() && text_[i] == '-' &&
             (isAsciiAlpha(text_[i + 1]) || isDigit(text_[i + 1]))) {
        ++i;
        while (i < text_.size() && (isAsciiAlpha(text_[i]) || isDigit(text_[i]))) ++i;
      }
      tok.kind = TokenKind::LangTag;
      tok.text = text_.substr(start, i - start);
      tok.value.assign(text_.substr(start + 1, i - start - 1));
      pos_ = i;
      return;
    }
    case '_':
      if (peekc(1) == ':') return lexBlankLabel(tok);
      fail("unexpected '_'");
    default:
      break;
  }
  if (isDigit(c)) return lexNumber(tok, start);
  if (c == ':') return lexPrefixedNameOrWord(tok);
  std::size_t len;
  char32_t cp = decodeUtf8(text_, pos_, len);
  if (len == 0) fail("invalid UTF-8 in query text");
  if (isPnCharsBase(cp)) return lexPrefixedNameOrWord(tok);
  if (cp < 0x80) fail(std::string("unexpected character '") + c + "'");
  fail("unexpected character '" + std::string(text_.substr(pos_, len)) + "'");
}

void Lexer::lexIri(Token& tok) {
  std::size_t start = pos_;
  std::size_t i = pos_ + 1;
  bool escaped = false;
  // First pass: is this an IRIREF? ([^<>"{}|^`\]-[#x00-#x20])* '>', with \u escapes.
  for (;;) {
    if (i >= text_.size()) break;
    auto u = static_cast<unsigned char>(text_[i]);
    char ch = text_[i];
    if (ch == '>') {
      // an IRI reference
      tok.kind = TokenKind::IriRef;
      tok.text = text_.substr(start, i + 1 - start);
      if (!escaped) {
        tok.value.assign(text_.substr(start + 1, i - start - 1));
        pos_ = i + 1;
        return;
      }
      pos_ = start + 1;
      while (pos_ < i) {
        if (text_[pos_] == '\\') {
          ++pos_;
          appendCodepointEscape(tok.value, text_[pos_] == 'u' ? 4 : 8);
          const std::string& v = tok.value;
          char last = v.empty() ? '\0' : v.back();
          if (static_cast<unsigned char>(last) <= 0x20 || last == '<' || last == '>' ||
              last == '"' || last == '{' || last == '}' || last == '|' || last == '^' ||
              last == '`' || last == '\\')
            fail("character not allowed in an IRI");
        } else {
          tok.value += text_[pos_++];
        }
      }
      pos_ = i + 1;
      return;
    }
    if (u <= 0x20 || ch == '<' || ch == '"' || ch == '{' || ch == '}' || ch == '|' || ch == '^' ||
        ch == '`')
      break;
    if (ch == '\\') {
      char e = i + 1 < text_.size() ? text_[i + 1] : '\0';
      std::size_t digits = e == 'u' ? 4 : e == 'U' ? 8 : 0;
      if (digits == 0) break;
      bool ok = i + 1 + digits < text_.size();
      for (std::size_t k = 0; ok && k < digits; ++k) ok = isHex(text_[i + 2 + k]);
      if (!ok) break;
      escaped = true;
      i += 2 + digits;
      continue;
    }
    ++i;
  }
  // Not an IRI: the relational operator.
  tok.kind = peekc(1) == '=' ? TokenKind::LessEqual : TokenKind::Less;
  std::size_t n = tok.kind == TokenKind::LessEqual ? 2 : 1;
  tok.text = text_.substr(start, n);
  pos_ += n;
}

void Lexer::lexString(Token& tok) {
  std::size_t start = pos_;
  char q = text_[pos_];
  bool isLong = peekc(1) == q && peekc(2) == q;
  pos_ += isLong ? 3 : 1;
  std::size_t chunk = pos_;  // start of a run of unescaped characters
  auto flush = [&] { tok.value.append(text_.data() + chunk, pos_ - chunk); };
  for (;;) {
    if (pos_ >= text_.size()) {
      pos_ = start;
      fail("unterminated string");
    }
    char c = text_[pos_];
    if (c == q) {
      if (!isLong) {
        flush();
        ++pos_;
        break;
      }
      if (peekc(1) == q && peekc(2) == q) {
        // """" ends with the last three quotes: a quote just before them belongs to the string
        std::size_t end = pos_;
        while (end + 3 < text_.size() && text_[end + 3] == q && end - pos_ < 2) ++end;
        pos_ = end;
        flush();
        pos_ += 3;
        break;
      }
      ++pos_;
      continue;
    }
    if (c == '\\') {
      flush();
      char e = peekc(1);
      switch (e) {
        case 't':
          tok.value += '\t';
          break;
        case 'b':
          tok.value += '\b';
          break;
        case 'n':
          tok.value += '\n';
          break;
        case 'r':
          tok.value += '\r';
          break;
        case 'f':
          tok.value += '\f';
          break;
        case '"':
          tok.value += '"';
          break;
        case '\'':
          tok.value += '\'';
          break;
        case '\\':
          tok.value += '\\';
          break;
        case 'u':
        case 'U':
          ++pos_;
          appendCodepointEscape(tok.value, e == 'u' ? 4 : 8);
          chunk = pos_;
          continue;
        default:
          ++pos_;
          fail(std::string("invalid escape sequence '\\") + e + "' in string");
      }
      pos_ += 2;
      chunk = pos_;
      continue;
    }
    if (!isLong && (c == '\n' || c == '\r')) fail("line break in a short string");
    if (c == '\n') {
      ++line_;
      lineStart_ = pos_ + 1;
    }
    if (static_cast<unsigned char>(c) >= 0x80) {
      std::size_t len;
      decodeUtf8(text_, pos_, len);
      if (len == 0) fail("invalid UTF-8 in string");
      pos_ += len;
      continue;
    }
    ++pos_;
  }
  tok.kind = TokenKind::String;
  tok.text = text_.substr(start, pos_ - start);
}

void Lexer::lexNumber(Token& tok, std::size_t start) {
  // pos_ is after an optional sign
  bool decimal = false, dbl = false;
  while (isDigit(peekc())) ++pos_;
  if (peekc() == '.') {
    if (isDigit(peekc(1))) {
      decimal = true;
      ++pos_;
      while (isDigit(peekc())) ++pos_;
    } else if ((peekc(1) == 'e' || peekc(1) == 'E') && pos_ > start && isDigit(text_[pos_ - 1]) &&
               (isDigit(peekc(2)) || ((peekc(2) == '+' || peekc(2) == '-') && isDigit(peekc(3))))) {
      ++pos_;  // "1.e5"
      decimal = true;
    }
  }
  if (peekc() == 'e' || peekc() == 'E') {
    std::size_t k = 1;
    if (peekc(1) == '+' || peekc(1) == '-') k = 2;
    if (isDigit(peekc(k))) {
      pos_ += k;
      while (isDigit(peekc())) ++pos_;
      dbl = true;
    } else if (decimal && text_[pos_ - 1] == '.') {
      fail("expected digits in the exponent");
    }
  }
  tok.kind = dbl ? TokenKind::Double : decimal ? TokenKind::Decimal : TokenKind::Integer;
  tok.text = text_.substr(start, pos_ - start);
}

void Lexer::lexVar(Token& tok) {
  std::size_t start = pos_;
  std::size_t i = pos_ + 1;
  std::size_t len;
  bool first = true;
  while (i < text_.size()) {
    char32_t cp = decodeUtf8(text_, i, len);
    if (len == 0) break;
    if (first ? !(isPnCharsU(cp) || (cp >= '0' && cp <= '9')) : !isVarNameChar(cp)) break;
    first = false;
    i += len;
  }
  if (first) {
    if (text_[start] == '?') {
      tok.kind = TokenKind::Question;
      tok.text = text_.substr(start, 1);
      pos_ = start + 1;
      return;
    }
    fail("expected a variable name after '$'");
  }
  tok.kind = TokenKind::Var;
  tok.text = text_.substr(start, i - start);
  tok.value.assign(text_.substr(start + 1, i - start - 1));
  pos_ = i;
}

void Lexer::lexBlankLabel(Token& tok) {
  // [142] BLANK_NODE_LABEL ::= '_:' ( PN_CHARS_U | [0-9] ) ((PN_CHARS|'.')* PN_CHARS)?
  std::size_t start = pos_;
  std::size_t i = pos_ + 2;
  std::size_t len;
  char32_t cp = i < text_.size() ? decodeUtf8(text_, i, len) : 0;
  if (i >= text_.size() || len == 0 || !(isPnCharsU(cp) || (cp >= '0' && cp <= '9'))) {
    pos_ = i;
    fail("expected a blank node label after '_:'");
  }
  i += len;
  std::size_t lastGood = i;
  while (i < text_.size()) {
    cp = decodeUtf8(text_, i, len);
    if (len == 0) break;
    if (cp == '.') {
      i += 1;
      continue;
    }
    if (!isPnChars(cp)) break;
    i += len;
    lastGood = i;
  }
  tok.kind = TokenKind::BlankLabel;
  tok.text = text_.substr(start, lastGood - start);
  tok.value.assign(text_.substr(start + 2, lastGood - start - 2));
  pos_ = lastGood;
}

void Lexer::lexPrefixedNameOrWord(Token& tok) {
  std::size_t start = pos_;
  std::size_t i = pos_;
  std::size_t len;
  // [168] PN_PREFIX ::= PN_CHARS_BASE ((PN_CHARS|'.')* PN_CHARS)?
  std::size_t lastGood = i;
  if (text_[i] != ':') {
    decodeUtf8(text_, i, len);
    i += len;
    lastGood = i;
    while (i < text_.size()) {
      char32_t cp = decodeUtf8(text_, i, len);
      if (len == 0) break;
      if (cp == '.') {
        i += 1;
        continue;
      }
      if (!isPnChars(cp)) break;
      i += len;
      lastGood = i;
    }
  }
  if (lastGood < text_.size() && text_[lastGood] == ':') {
    tok.value.assign(text_.substr(start, lastGood - start));
    pos_ = lastGood + 1;
    if (lexLocalName(tok)) {
      tok.kind = TokenKind::PNameLn;
    } else {
      tok.kind = TokenKind::PNameNs;
    }
    tok.text = text_.substr(start, pos_ - start);
    return;
  }
  // A bare word: keywords and function names are ASCII letters, digits and '_'.
  i = start;
  while (i < text_.size() && (isAsciiAlpha(text_[i]) || isDigit(text_[i]) || text_[i] == '_')) ++i;
  if (i == start) fail("unexpected character");
  tok.kind = TokenKind::Name;
  tok.text = text_.substr(start, i - start);
  pos_ = i;
}

bool Lexer::lexLocalName(Token& tok) {
  // [169] PN_LOCAL ::= (PN_CHARS_U | ':' | [0-9] | PLX ) ((PN_CHARS | '.' | ':' | PLX)*
  //                    (PN_CHARS | ':' | PLX) )?
  std::string& out = tok.local;
  std::size_t i = pos_;
  std::size_t goodPos = i, goodLen = 0;
  bool first = true;
  while (i < text_.size()) {
    char c = text_[i];
    if (c == '%') {
      if (i + 2 < text_.size() && isHex(text_[i + 1]) && isHex(text_[i + 2])) {
        out.append(text_.substr(i, 3));
        i += 3;
      } else {
        pos_ = i;
        fail("'%' in a local name must be followed by two hex digits");
      }
    } else if (c == '\\') {
      if (i + 1 < text_.size() && isLocalEscapable(text_[i + 1])) {
        out += text_[i + 1];
        i += 2;
      } else {
        pos_ = i;
        fail("invalid escape in a local name");
      }
    } else if (c == ':') {
      out += c;
      ++i;
    } else if (c == '.') {
      if (first) break;
      out += c;
      ++i;
      continue;  // a '.' cannot end a local name
    } else {
      std::size_t len;
      char32_t cp = decodeUtf8(text_, i, len);
      if (len == 0) break;
      bool ok = first ? (isPnCharsU(cp) || (cp >= '0' && cp <= '9')) : isPnChars(cp);
      if (!ok) break;
      out.append(text_.substr(i, len));
      i += len;
    }
    first = false;
    goodPos = i;
    goodLen = out.size();
  }
  out.resize(goodLen);
  pos_ = goodPos;
  return goodLen > 0;
}

}  // namespace rkg::query::parse
