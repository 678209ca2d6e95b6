// SPDX-License-Identifier: MIT
// The streaming results writers.
#include "query/results/writer.h"

#include <stdexcept>

#include "query/results/detail/escape.h"

namespace rkg::query::results {

using storage::TermKind;
namespace vocab = storage::vocab;

// ---------------------------------------------------------------------------------------------
// ResultsWriter: the call protocol.

void ResultsWriter::begin(std::span<const std::string_view> variables) {
  if (state_ != State::Fresh) throw std::logic_error("ResultsWriter: begin() after output");
  state_ = State::Rows;
  width_ = variables.size();
  doBegin(variables);
  afterRow();
}

void ResultsWriter::begin(std::span<const std::string> variables) {
  std::vector<std::string_view> views(variables.begin(), variables.end());
  begin(std::span<const std::string_view>(views));
}

void ResultsWriter::begin(std::initializer_list<std::string_view> variables) {
  begin(std::span<const std::string_view>(variables.begin(), variables.size()));
}

void ResultsWriter::row(std::span<const std::optional<TermView>> values) {
  if (state_ != State::Rows) throw std::logic_error("ResultsWriter: row() outside begin()/end()");
  if (values.size() != width_)
    throw std::logic_error("ResultsWriter: row of " + std::to_string(values.size()) +
                           " values for " + std::to_string(width_) + " variables");
  ++rows_;
  doRow(values);
  afterRow();
}

void ResultsWriter::row(std::initializer_list<std::optional<TermView>> values) {
  row(std::span<const std::optional<TermView>>(values.begin(), values.size()));
}

void ResultsWriter::end() {
  if (state_ != State::Rows) throw std::logic_error("ResultsWriter: end() without begin()");
  state_ = State::Done;
  doEnd();
  afterDone();
}

void ResultsWriter::boolean(bool value) {
  if (state_ != State::Fresh) throw std::logic_error("ResultsWriter: boolean() after output");
  state_ = State::Done;
  doBoolean(value);
  afterDone();
}

// ---------------------------------------------------------------------------------------------
// TextResultsWriter: buffering.

TextResultsWriter::TextResultsWriter(ChunkSink sink, WriterOptions options)
    : sink_(std::move(sink)), out_(&own_), flushBytes_(options.flushBytes) {
  own_.reserve(flushBytes_ + 1024);
}

TextResultsWriter::TextResultsWriter(std::string& target) : out_(&target), base_(target.size()) {}

void TextResultsWriter::flush() {
  if (!sink_ || out_->empty()) return;
  flushed_ += out_->size();
  sink_(*out_);
  out_->clear();  // keeps the capacity: no allocation on the next rows
}

// ---------------------------------------------------------------------------------------------
// JSON

namespace {

inline bool isPlainString(TermView t) {
  return t.lang.empty() && (t.datatype.empty() || t.datatype == vocab::kXsdString);
}

void appendJsonTerm(std::string& out, TermView t) {
  switch (t.kind) {
    case TermKind::Iri:
      out += R"({"type":"uri","value":")";
      break;
    case TermKind::Blank:
      out += R"({"type":"bnode","value":")";
      break;
    case TermKind::Literal:
      out += R"({"type":"literal","value":")";
      break;
  }
  escape::appendJsonString(out, t.value);
  out += '"';
  if (t.isLiteral()) {
    if (!t.lang.empty()) {
      out += R"(,"xml:lang":")";
      escape::appendJsonString(out, t.lang);
      out += '"';
    } else if (!isPlainString(t)) {
      out += R"(,"datatype":")";
      escape::appendJsonString(out, t.datatype);
      out += '"';
    }
  }
  out += '}';
}

}  // namespace

void JsonResultsWriter::doBegin(std::span<const std::string_view> variables) {
  std::string& o = out();
  o += R"({"head":{"vars":[)";
  keys_.clear();
  keys_.reserve(variables.size());
  for (std::size_t i = 0; i < variables.size(); ++i) {
    if (i) o += ',';
    o += '"';
    escape::appendJsonString(o, variables[i]);
    o += '"';
    std::string key = "\"";
    escape::appendJsonString(key, variables[i]);
    key += "\":";
    keys_.push_back(std::move(key));
  }
  o += R"(]},"results":{"bindings":[)";
  first_ = true;
}

void JsonResultsWriter::doRow(std::span<const std::optional<TermView>> values) {
  std::string& o = out();
  o += first_ ? "\n{" : ",\n{";
  first_ = false;
  bool firstBinding = true;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!values[i]) continue;
    if (!firstBinding) o += ',';
    firstBinding = false;
    o += keys_[i];
    appendJsonTerm(o, *values[i]);
  }
  o += '}';
}

void JsonResultsWriter::doEnd() { out() += "\n]}}\n"; }

void JsonResultsWriter::doBoolean(bool value) {
  out() += value ? "{\"head\":{},\"boolean\":true}\n" : "{\"head\":{},\"boolean\":false}\n";
}

// ---------------------------------------------------------------------------------------------
// XML

namespace {
constexpr std::string_view kXmlProlog =
    "<?xml version=\"1.0\"?>\n<sparql xmlns=\"http://www.w3.org/2005/sparql-results#\">\n";
}

void XmlResultsWriter::doBegin(std::span<const std::string_view> variables) {
  std::string& o = out();
  o += kXmlProlog;
  o += "<head>\n";
  openings_.clear();
  openings_.reserve(variables.size());
  for (std::string_view v : variables) {
    std::string name;
    escape::appendXmlAttribute(name, v);
    o += "  <variable name=\"";
    o += name;
    o += "\"/>\n";
    openings_.push_back("<binding name=\"" + name + "\">");
  }
  o += "</head>\n<results>\n";
}

void XmlResultsWriter::doRow(std::span<const std::optional<TermView>> values) {
  std::string& o = out();
  o += "<result>";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!values[i]) continue;
    const TermView& t = *values[i];
    o += openings_[i];
    switch (t.kind) {
      case TermKind::Iri:
        o += "<uri>";
        escape::appendXmlText(o, t.value);
        o += "</uri>";
        break;
      case TermKind::Blank:
        o += "<bnode>";
        escape::appendXmlText(o, t.value);
        o += "</bnode>";
        break;
      case TermKind::Literal:
        if (!t.lang.empty()) {
          o += "<literal xml:lang=\"";
          escape::appendXmlAttribute(o, t.lang);
          o += "\">";
        } else if (!isPlainString(t)) {
          o += "<literal datatype=\"";
          escape::appendXmlAttribute(o, t.datatype);
          o += "\">";
        } else {
          o += "<literal>";
        }
        escape::appendXmlText(o, t.value);
        o += "</literal>";
        break;
    }
    o += "</binding>";
  }
  o += "</result>\n";
}

void XmlResultsWriter::doEnd() { out() += "</results>\n</sparql>\n"; }

void XmlResultsWriter::doBoolean(bool value) {
  std::string& o = out();
  o += kXmlProlog;
  o += "<head/>\n";
  o += value ? "<boolean>true</boolean>\n" : "<boolean>false</boolean>\n";
  o += "</sparql>\n";
}

// ---------------------------------------------------------------------------------------------
// CSV

void CsvResultsWriter::doBegin(std::span<const std::string_view> variables) {
  std::string& o = out();
  for (std::size_t i = 0; i < variables.size(); ++i) {
    if (i) o += ',';
    escape::appendCsvField(o, variables[i]);
  }
  o += "\r\n";
}

void CsvResultsWriter::doRow(std::span<const std::optional<TermView>> values) {
  std::string& o = out();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) o += ',';
    if (!values[i]) continue;
    const TermView& t = *values[i];
    if (t.isBlank()) {
      if (t.value.find_first_of(",\"\r\n") == std::string_view::npos) {
        o += "_:";
        o += t.value;
      } else {
        // A label no blank-node syntax allows; keep the field well-formed anyway.
        o += "\"_:";
        std::size_t start = o.size();
        escape::appendCsvField(o, t.value);
        // appendCsvField quoted the label: drop its opening quote, ours stands.
        o.erase(start, 1);
      }
    } else if (t.value.empty()) {
      o += "\"\"";  // an empty string, told apart from an unbound (empty) field
    } else {
      escape::appendCsvField(o, t.value);
    }
  }
  o += "\r\n";
}

void CsvResultsWriter::doEnd() {}

void CsvResultsWriter::doBoolean(bool value) {
  out() += value ? "_askResult\r\ntrue\r\n" : "_askResult\r\nfalse\r\n";
}

// ---------------------------------------------------------------------------------------------
// TSV

void TsvResultsWriter::doBegin(std::span<const std::string_view> variables) {
  std::string& o = out();
  for (std::size_t i = 0; i < variables.size(); ++i) {
    if (i) o += '\t';
    o += '?';
    o += variables[i];
  }
  o += '\n';
}

void TsvResultsWriter::doRow(std::span<const std::optional<TermView>> values) {
  std::string& o = out();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) o += '\t';
    if (values[i]) escape::appendTsvTerm(o, *values[i]);
  }
  o += '\n';
}

void TsvResultsWriter::doEnd() {}

void TsvResultsWriter::doBoolean(bool value) {
  out() += value ? "?_askResult\ntrue\n" : "?_askResult\nfalse\n";
}

// ---------------------------------------------------------------------------------------------
// Factory, collection, replay.

std::unique_ptr<TextResultsWriter> makeWriter(Format format, ChunkSink sink,
                                              WriterOptions options) {
  switch (format) {
    case Format::Json:
      return std::make_unique<JsonResultsWriter>(std::move(sink), options);
    case Format::Xml:
      return std::make_unique<XmlResultsWriter>(std::move(sink), options);
    case Format::Csv:
      return std::make_unique<CsvResultsWriter>(std::move(sink), options);
    case Format::Tsv:
      return std::make_unique<TsvResultsWriter>(std::move(sink), options);
  }
  return nullptr;
}

std::unique_ptr<TextResultsWriter> makeWriter(Format format, std::string& target) {
  switch (format) {
    case Format::Json:
      return std::make_unique<JsonResultsWriter>(target);
    case Format::Xml:
      return std::make_unique<XmlResultsWriter>(target);
    case Format::Csv:
      return std::make_unique<CsvResultsWriter>(target);
    case Format::Tsv:
      return std::make_unique<TsvResultsWriter>(target);
  }
  return nullptr;
}

std::unique_ptr<TextResultsWriter> makeWriter(std::string_view nameOrMediaType, ChunkSink sink,
                                              WriterOptions options) {
  auto format = parseFormat(nameOrMediaType);
  if (!format) return nullptr;
  return makeWriter(*format, std::move(sink), options);
}

void TableBuilder::doBegin(std::span<const std::string_view> variables) {
  result_ = QueryResult{};
  result_.table.variables.assign(variables.begin(), variables.end());
}

void TableBuilder::doRow(std::span<const std::optional<TermView>> values) {
  ResultRow& r = result_.table.rows.emplace_back();
  r.reserve(values.size());
  for (const auto& v : values) {
    if (v)
      r.push_back(Term::fromView(*v));
    else
      r.push_back(std::nullopt);
  }
}

void replay(const QueryResult& result, ResultsWriter& writer) {
  if (result.boolean) {
    writer.boolean(*result.boolean);
    return;
  }
  writer.begin(std::span<const std::string>(result.table.variables));
  std::vector<std::optional<TermView>> values(result.table.variables.size());
  for (const ResultRow& r : result.table.rows) {
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i < r.size() && r[i])
        values[i] = r[i]->view();
      else
        values[i].reset();
    }
    writer.row(values);
  }
  writer.end();
}

std::string serialize(const QueryResult& result, Format format) {
  std::string out;
  auto writer = makeWriter(format, out);
  replay(result, *writer);
  return out;
}

}  // namespace rkg::query::results
