// SPDX-License-Identifier: MIT
// Streaming writers for SPARQL query results: JSON, XML, CSV and TSV.
//
// A writer receives begin(variables), row(values)... end() for a SELECT answer, or
// boolean(b) for an ASK answer, and serializes as it goes into a reusable buffer. With a
// chunk sink, the buffer is handed over whenever it passes `flushBytes` (and at the end), so
// the HTTP layer can send the first rows before the last ones are computed; without one, the
// writer appends to a caller's std::string. The row path makes no heap allocation once the
// buffer has grown to its working size.
#pragma once

#include <cstddef>
#include <functional>
#include <initializer_list>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "query/results/format.h"
#include "query/results/table.h"
#include "storage/term.h"

namespace rkg::query::results {

/// Receives the answer of a query as a stream. Call either begin, row*, end (SELECT) or
/// boolean once (ASK). row() takes one entry per variable given to begin(), nullopt for an
/// unbound variable; the views need only live for the call. Misuse (row before begin, a row
/// of the wrong width, a second begin) throws std::logic_error.
class ResultsWriter {
 public:
  virtual ~ResultsWriter() = default;

  void begin(std::span<const std::string_view> variables);
  void begin(std::span<const std::string> variables);
  void begin(std::initializer_list<std::string_view> variables);
  void row(std::span<const std::optional<TermView>> values);
  void row(std::initializer_list<std::optional<TermView>> values);
  void end();
  void boolean(bool value);

  /// The number of variables given to begin().
  std::size_t width() const { return width_; }
  std::size_t rowCount() const { return rows_; }

 protected:
  virtual void doBegin(std::span<const std::string_view> variables) = 0;
  virtual void doRow(std::span<const std::optional<TermView>> values) = 0;
  virtual void doEnd() = 0;
  virtual void doBoolean(bool value) = 0;
  /// Hooks run after each row and after end()/boolean() (buffer management).
  virtual void afterRow() {}
  virtual void afterDone() {}

 private:
  enum class State { Fresh, Rows, Done };
  State state_ = State::Fresh;
  std::size_t width_ = 0;
  std::size_t rows_ = 0;
};

/// Called with each chunk of serialized output; the view is valid only during the call.
using ChunkSink = std::function<void(std::string_view chunk)>;

struct WriterOptions {
  /// The buffer is handed to the sink once it holds at least this many bytes.
  std::size_t flushBytes = 16 * 1024;
};

/// A writer that serializes to text in one of the four formats.
class TextResultsWriter : public ResultsWriter {
 public:
  /// Output goes to `sink` in chunks.
  TextResultsWriter(ChunkSink sink, WriterOptions options);
  /// Output is appended to `target` (which must outlive the writer); flush() does nothing.
  explicit TextResultsWriter(std::string& target);

  virtual Format format() const = 0;
  std::string_view mediaType() const { return results::mediaType(format()); }

  /// Hands whatever is buffered to the sink now (e.g. when a slow query has produced a few
  /// rows and the server wants them on the wire).
  void flush();
  /// Bytes produced so far, flushed or not.
  std::size_t bytesWritten() const { return flushed_ + (out_->size() - base_); }

 protected:
  /// The buffer to append to.
  std::string& out() { return *out_; }
  void afterRow() final {
    if (sink_ && out_->size() >= flushBytes_) flush();
  }
  void afterDone() final { flush(); }

 private:
  ChunkSink sink_;
  std::string own_;
  std::string* out_;
  std::size_t base_ = 0;  ///< size of the caller's target string when the writer was made
  std::size_t flushed_ = 0;
  std::size_t flushBytes_ = 16 * 1024;
};

/// SPARQL 1.1 Query Results JSON Format (application/sparql-results+json). Strings are
/// escaped per RFC 8259 (control characters as \n, \t, \u00XX, also U+2028/U+2029); bytes
/// that are not well-formed UTF-8 are written as U+FFFD, so the output is always valid JSON
/// and never holds a lone surrogate.
class JsonResultsWriter final : public TextResultsWriter {
 public:
  using TextResultsWriter::TextResultsWriter;
  Format format() const override { return Format::Json; }

 private:
  void doBegin(std::span<const std::string_view> variables) override;
  void doRow(std::span<const std::optional<TermView>> values) override;
  void doEnd() override;
  void doBoolean(bool value) override;
  std::vector<std::string> keys_;  ///< `"name":` per variable, escaped once in begin()
  bool first_ = true;
};

/// SPARQL Query Results XML Format (application/sparql-results+xml). &, <, > and (in
/// attributes) " are escaped, CR as &#13; so that it survives XML line-end normalisation.
/// Characters XML 1.0 cannot carry at all (C0 controls other than tab/LF/CR, U+FFFE/U+FFFF)
/// and ill-formed UTF-8 are written as U+FFFD.
class XmlResultsWriter final : public TextResultsWriter {
 public:
  using TextResultsWriter::TextResultsWriter;
  Format format() const override { return Format::Xml; }

 private:
  void doBegin(std::span<const std::string_view> variables) override;
  void doRow(std::span<const std::optional<TermView>> values) override;
  void doEnd() override;
  void doBoolean(bool value) override;
  std::vector<std::string> openings_;  ///< `<binding name="...">` per variable
};

/// SPARQL 1.1 CSV (text/csv): a header of variable names, then per row IRIs bare, literals as
/// their lexical form only, blank nodes as _:label and unbound as an empty field (an empty
/// string literal as "", which RFC 4180 reads as the same empty field but lets our reader
/// tell the two apart); fields with a comma, double quote, CR or LF are quoted (quotes
/// doubled); lines end in CRLF.
/// An ASK answer is written as the one-column table `_askResult` / `true|false`.
class CsvResultsWriter final : public TextResultsWriter {
 public:
  using TextResultsWriter::TextResultsWriter;
  Format format() const override { return Format::Csv; }

 private:
  void doBegin(std::span<const std::string_view> variables) override;
  void doRow(std::span<const std::optional<TermView>> values) override;
  void doEnd() override;
  void doBoolean(bool value) override;
};

/// SPARQL 1.1 TSV (text/tab-separated-values): a header of ?variables, then terms in their
/// SPARQL/N-Triples syntax (<iri>, _:label, "lexical"@lang, "lexical"^^<datatype>, tabs and
/// newlines escaped), with xsd:integer, xsd:decimal and xsd:double written bare when their
/// lexical form is Turtle's number syntax for that type; unbound is an empty field; lines end
/// in LF. An ASK answer is written as `?_askResult` / `true|false`.
class TsvResultsWriter final : public TextResultsWriter {
 public:
  using TextResultsWriter::TextResultsWriter;
  Format format() const override { return Format::Tsv; }

 private:
  void doBegin(std::span<const std::string_view> variables) override;
  void doRow(std::span<const std::optional<TermView>> values) override;
  void doEnd() override;
  void doBoolean(bool value) override;
};

/// The writer for `format`, writing chunks to `sink`.
std::unique_ptr<TextResultsWriter> makeWriter(Format format, ChunkSink sink,
                                              WriterOptions options = {});
/// The writer for `format`, appending to `target`.
std::unique_ptr<TextResultsWriter> makeWriter(Format format, std::string& target);
/// The writer for a short name (json, xml, csv, tsv) or media type; nullptr when unknown.
std::unique_ptr<TextResultsWriter> makeWriter(std::string_view nameOrMediaType, ChunkSink sink,
                                              WriterOptions options = {});

/// A writer that collects the answer into a QueryResult (for tests and the conformance
/// runner). The table is complete after end() or boolean().
class TableBuilder final : public ResultsWriter {
 public:
  const QueryResult& result() const { return result_; }
  QueryResult take() { return std::move(result_); }

 private:
  void doBegin(std::span<const std::string_view> variables) override;
  void doRow(std::span<const std::optional<TermView>> values) override;
  void doEnd() override {}
  void doBoolean(bool value) override { result_.boolean = value; }
  QueryResult result_;
};

/// Sends a materialised result through a writer (begin/rows/end, or boolean).
void replay(const QueryResult& result, ResultsWriter& writer);
/// The whole document for `result` in `format`.
std::string serialize(const QueryResult& result, Format format);

}  // namespace rkg::query::results
