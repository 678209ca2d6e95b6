// SPDX-License-Identifier: MIT
// Reading SPARQL 1.1 CSV and TSV results.
#include <cctype>

#include "query/results/detail/escape.h"
#include "query/results/detail/reader_util.h"
#include "query/results/reader.h"

namespace rkg::query::results {

namespace {

// ---------------------------------------------------------------------------------------------
// CSV (RFC 4180, with LF accepted as well as CRLF)

struct CsvField {
  std::string text;
  bool quoted = false;
};

class CsvScanner {
 public:
  explicit CsvScanner(std::string_view text) : s_(text) {}

  bool atEnd() const { return i_ >= s_.size(); }

  /// Reads one record; the scanner must not be at the end.
  void record(std::vector<CsvField>& fields) {
    fields.clear();
    recordStart_ = i_;
    while (true) {
      CsvField& f = fields.emplace_back();
      field(f);
      if (i_ >= s_.size()) return;
      char c = s_[i_];
      if (c == ',') {
        ++i_;
        continue;
      }
      // End of line: CRLF, LF or a lone CR.
      if (c == '\r') ++i_;
      if (i_ < s_.size() && s_[i_] == '\n') ++i_;
      return;
    }
  }

  [[noreturn]] void fail(const std::string& message) const { failAt(i_, message); }
  [[noreturn]] void failAt(std::size_t offset, const std::string& message) const {
    unsigned line, column;
    detail::lineColumn(s_, offset, line, column);
    throw ResultsParseError("CSV results: " + message, line, column);
  }

  std::size_t recordStart() const { return recordStart_; }

 private:
  void field(CsvField& f) {
    if (i_ < s_.size() && s_[i_] == '"') {
      f.quoted = true;
      ++i_;
      while (true) {
        if (i_ >= s_.size()) fail("unterminated quoted field");
        char c = s_[i_++];
        if (c == '"') {
          if (i_ < s_.size() && s_[i_] == '"') {
            f.text += '"';
            ++i_;
            continue;
          }
          break;
        }
        f.text += c;
      }
      if (i_ < s_.size() && s_[i_] != ',' && s_[i_] != '\r' && s_[i_] != '\n')
        fail("text after a closing quote");
      return;
    }
    std::size_t start = i_;
    while (i_ < s_.size() && s_[i_] != ',' && s_[i_] != '\r' && s_[i_] != '\n') ++i_;
    f.text.assign(s_.data() + start, i_ - start);
  }

  std::string_view s_;
  std::size_t i_ = 0;
  std::size_t recordStart_ = 0;
};

std::optional<Term> csvTerm(const CsvField& f) {
  if (f.text.empty()) {
    if (f.quoted) return Term::literal("");
    return std::nullopt;
  }
  if (f.text.size() > 2 && f.text[0] == '_' && f.text[1] == ':')
    return Term::blank(std::string_view(f.text).substr(2));
  return Term::literal(f.text);
}

// ---------------------------------------------------------------------------------------------
// TSV terms

class TsvTermParser {
 public:
  TsvTermParser(std::string_view field, std::string_view whole, std::size_t offset)
      : s_(field), whole_(whole), offset_(offset) {}

  std::optional<Term> parse() {
    skipSpace();
    if (i_ == s_.size()) return std::nullopt;  // unbound
    Term t = term();
    skipSpace();
    if (i_ != s_.size()) fail("unexpected text after a term");
    return t;
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    unsigned line, column;
    detail::lineColumn(whole_, offset_ + i_, line, column);
    throw ResultsParseError("TSV results: " + message, line, column);
  }

  void skipSpace() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\r')) ++i_;
  }

  char32_t hex(std::size_t digits) {
    if (i_ + digits > s_.size()) fail("short \\u escape");
    char32_t v = 0;
    for (std::size_t k = 0; k < digits; ++k) {
      char c = s_[i_++];
      v <<= 4;
      if (c >= '0' && c <= '9')
        v |= static_cast<char32_t>(c - '0');
      else if (c >= 'a' && c <= 'f')
        v |= static_cast<char32_t>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F')
        v |= static_cast<char32_t>(c - 'A' + 10);
      else
        fail("bad hex digit in \\u escape");
    }
    return v;
  }

  void uchar(std::string& out, char kind) {
    char32_t cp = hex(kind == 'u' ? 4 : 8);
    if (!detail::appendUtf8(out, cp)) fail("\\u escape of a surrogate or beyond U+10FFFF");
  }

  std::string iri() {
    ++i_;  // '<'
    std::string out;
    while (true) {
      if (i_ >= s_.size()) fail("unterminated IRI");
      char c = s_[i_++];
      if (c == '>') break;
      if (c == '\\') {
        if (i_ >= s_.size() || (s_[i_] != 'u' && s_[i_] != 'U')) fail("bad escape in an IRI");
        uchar(out, s_[i_++]);
        continue;
      }
      if (static_cast<unsigned char>(c) <= 0x20 || c == '<' || c == '"' || c == '{' || c == '}' ||
          c == '|' || c == '^' || c == '`')
        fail("character not allowed in an IRI");
      out += c;
    }
    return out;
  }

  std::string string() {
    char q = s_[i_];
    bool longForm = s_.substr(i_, 3) == std::string(3, q);
    i_ += longForm ? 3 : 1;
    std::string out;
    while (true) {
      if (i_ >= s_.size()) fail("unterminated string");
      char c = s_[i_];
      if (c == q) {
        if (!longForm) {
          ++i_;
          break;
        }
        if (s_.substr(i_, 3) == std::string(3, q) && (i_ + 3 >= s_.size() || s_[i_ + 3] != q)) {
          i_ += 3;
          break;
        }
        out += c;
        ++i_;
        continue;
      }
      ++i_;
      if (c == '\\') {
        if (i_ >= s_.size()) fail("unterminated escape");
        char e = s_[i_++];
        switch (e) {
          case 't':
            out += '\t';
            break;
          case 'b':
            out += '\b';
            break;
          case 'n':
            out += '\n';
            break;
          case 'r':
            out += '\r';
            break;
          case 'f':
            out += '\f';
            break;
          case '"':
            out += '"';
            break;
          case '\'':
            out += '\'';
            break;
          case '\\':
            out += '\\';
            break;
          case 'u':
          case 'U':
            uchar(out, e);
            break;
          default:
            fail(std::string("unknown escape \\") + e);
        }
        continue;
      }
      if (!longForm && (c == '\n' || c == '\r')) fail("line break in a short string");
      out += c;
    }
    return out;
  }

  Term term() {
    char c = s_[i_];
    if (c == '<') return Term::iri(iri());
    if (c == '_') {
      if (i_ + 1 >= s_.size() || s_[i_ + 1] != ':') fail("expected _: for a blank node");
      i_ += 2;
      std::size_t start = i_;
      while (i_ < s_.size() && s_[i_] != ' ') ++i_;
      if (i_ == start) fail("empty blank node label");
      return Term::blank(s_.substr(start, i_ - start));
    }
    if (c == '"' || c == '\'') {
      std::string lexical = string();
      if (i_ < s_.size() && s_[i_] == '@') {
        ++i_;
        std::size_t start = i_;
        while (i_ < s_.size() &&
               (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '-'))
          ++i_;
        if (i_ == start) fail("empty language tag");
        return Term::langLiteral(lexical, s_.substr(start, i_ - start));
      }
      if (s_.substr(i_, 2) == "^^") {
        i_ += 2;
        if (i_ >= s_.size() || s_[i_] != '<') fail("expected <datatype IRI> after ^^");
        return Term::literal(lexical, iri());
      }
      return Term::literal(lexical);
    }
    // A bare token: a number or a boolean.
    std::size_t start = i_;
    while (i_ < s_.size() && s_[i_] != ' ' && s_[i_] != '\r') ++i_;
    std::string_view token = s_.substr(start, i_ - start);
    if (token == "true" || token == "false")
      return Term::literal(token, storage::vocab::kXsdBoolean);
    std::string_view dt = escape::turtleNumberDatatype(token);
    if (dt.empty()) {
      i_ = start;
      fail("not an RDF term: " + std::string(token));
    }
    return Term::literal(token, dt);
  }

  std::string_view s_;
  std::string_view whole_;
  std::size_t offset_;
  std::size_t i_ = 0;
};

/// Splits `line` on tabs.
void splitTabs(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t start = 0;
  while (true) {
    std::size_t tab = line.find('\t', start);
    if (tab == std::string_view::npos) {
      out.push_back(line.substr(start));
      return;
    }
    out.push_back(line.substr(start, tab - start));
    start = tab + 1;
  }
}

}  // namespace

QueryResult readCsvResults(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // byte-order mark
  CsvScanner scan(text);
  if (scan.atEnd()) scan.fail("empty document (no header line)");
  QueryResult result;
  ResultTable& table = result.table;
  std::vector<CsvField> fields;
  scan.record(fields);
  if (!(fields.size() == 1 && fields[0].text.empty() && !fields[0].quoted)) {
    for (const CsvField& f : fields) {
      if (f.text.empty()) scan.failAt(0, "empty variable name in the header");
      if (table.column(f.text) >= 0) scan.failAt(0, "variable " + f.text + " listed twice");
      table.variables.push_back(f.text);
    }
  }
  while (!scan.atEnd()) {
    scan.record(fields);
    bool emptyLine = fields.size() == 1 && fields[0].text.empty() && !fields[0].quoted;
    if (table.variables.empty()) {
      if (!emptyLine) scan.failAt(scan.recordStart(), "a value in a table without variables");
      table.rows.emplace_back();
      continue;
    }
    if (fields.size() != table.variables.size()) {
      // Trailing blank lines are not rows of a table wider than one column.
      if (emptyLine && table.variables.size() > 1) continue;
      scan.failAt(scan.recordStart(), "a row of " + std::to_string(fields.size()) +
                                          " fields under a header of " +
                                          std::to_string(table.variables.size()));
    }
    ResultRow& row = table.rows.emplace_back();
    row.reserve(fields.size());
    for (const CsvField& f : fields) row.push_back(csvTerm(f));
  }
  detail::detectAskTable(result);
  return result;
}

QueryResult readTsvResults(std::string_view text) {
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  QueryResult result;
  ResultTable& table = result.table;
  std::vector<std::string_view> fields;
  std::size_t pos = 0;
  bool header = true;
  while (pos < text.size() || header) {
    std::size_t nl = text.find('\n', pos);
    std::size_t lineEnd = nl == std::string_view::npos ? text.size() : nl;
    std::string_view line = text.substr(pos, lineEnd - pos);
    std::size_t lineStart = pos;
    pos = nl == std::string_view::npos ? text.size() : nl + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (header) {
      header = false;
      if (line.empty()) {
        if (text.empty()) throw ResultsParseError("TSV results: empty document (no header line)");
        continue;  // a table without variables
      }
      splitTabs(line, fields);
      for (std::string_view f : fields) {
        while (!f.empty() && f.front() == ' ') f.remove_prefix(1);
        while (!f.empty() && f.back() == ' ') f.remove_suffix(1);
        if (!f.empty() && (f.front() == '?' || f.front() == '$')) f.remove_prefix(1);
        if (f.empty()) {
          unsigned l, c;
          detail::lineColumn(text, lineStart, l, c);
          throw ResultsParseError("TSV results: empty variable name in the header", l, c);
        }
        if (table.column(f) >= 0)
          throw ResultsParseError("TSV results: variable ?" + std::string(f) + " listed twice", 1,
                                  1);
        table.variables.emplace_back(f);
      }
      continue;
    }
    if (table.variables.empty()) {
      if (!line.empty())
        throw ResultsParseError("TSV results: a value in a table without variables");
      table.rows.emplace_back();
      continue;
    }
    splitTabs(line, fields);
    if (fields.size() != table.variables.size()) {
      if (line.empty() && table.variables.size() > 1) continue;  // trailing blank line
      unsigned l, c;
      detail::lineColumn(text, lineStart, l, c);
      throw ResultsParseError("TSV results: a row of " + std::to_string(fields.size()) +
                                  " fields under a header of " +
                                  std::to_string(table.variables.size()),
                              l, c);
    }
    ResultRow& row = table.rows.emplace_back();
    row.reserve(fields.size());
    for (std::string_view f : fields) {
      std::size_t offset = static_cast<std::size_t>(f.data() - text.data());
      row.push_back(TsvTermParser(f, text, offset).parse());
    }
  }
  detail::detectAskTable(result);
  return result;
}

}  // namespace rkg::query::results
