// SPDX-License-Identifier: MIT
// Results readers: dispatch by format and by file name.
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "query/results/reader.h"

namespace rkg::query::results {

QueryResult readResults(std::string_view text, Format format) {
  switch (format) {
    case Format::Json:
      return readJsonResults(text);
    case Format::Xml:
      return readXmlResults(text);
    case Format::Csv:
      return readCsvResults(text);
    case Format::Tsv:
      return readTsvResults(text);
  }
  throw ResultsParseError("unknown results format");
}

std::string fileIri(const std::string& path) {
  std::error_code ec;
  std::filesystem::path abs = std::filesystem::absolute(path, ec);
  std::string p = (ec ? std::filesystem::path(path) : abs).lexically_normal().generic_string();
  std::string out = "file://";
  static const char* hex = "0123456789ABCDEF";
  for (unsigned char c : p) {
    // Keep unreserved characters and the path's sub-delimiters; percent-encode the rest.
    if (std::isalnum(c) || std::string_view("-._~/!$&'()*+,;=:@").find(static_cast<char>(c)) !=
                               std::string_view::npos) {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 0xF];
    }
  }
  return out;
}

QueryResult readResultsFile(const std::string& path, const std::string& baseIri) {
  if (auto format = formatFromExtension(path)) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw ResultsParseError(path + ": cannot open");
    std::ostringstream buf;
    buf << in.rdbuf();
    try {
      return readResults(buf.str(), *format);
    } catch (const ResultsParseError& e) {
      ResultsParseError withPath(path + ": " + e.what());
      withPath.line = e.line;
      withPath.column = e.column;
      throw withPath;
    }
  }
  auto result = readRdfResultSetFile(path, baseIri);
  if (!result) throw ResultsParseError(path + ": holds no rs:ResultSet");
  return std::move(*result);
}

}  // namespace rkg::query::results
