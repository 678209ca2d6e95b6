// SPDX-License-Identifier: MIT
// Accept headers and format parameters to answer formats; Content-Types to RDF syntaxes.
#include "server/negotiation.h"

#include "server/protocol.h"

namespace rkg::server {
namespace {

namespace results = query::results;

constexpr std::string_view kRdfTypes[] = {"text/turtle", "application/n-triples",
                                          "application/n-quads", "application/trig"};

AnswerFormat graphFormat(std::string_view accept, std::string_view formatParam) {
  std::optional<storage::RdfSyntax> syntax;
  if (!formatParam.empty()) {  // a format naming no RDF syntax leaves the choice to Accept
    syntax = storage::syntaxFromName(formatParam);
    if (!syntax) syntax = storage::syntaxFromMediaType(formatParam);
  }
  if (!syntax) {
    if (auto t = results::negotiate(accept, kRdfTypes))
      syntax = storage::syntaxFromMediaType(*t);
    else if (results::quality(accept, "text/plain") > 0)  // N-Triples' old type, still asked for
      syntax = storage::RdfSyntax::NTriples;
  }
  if (!syntax)
    throw ProtocolError(406, "no acceptable RDF syntax (offer: Turtle, N-Triples, N-Quads, TriG)");
  return {*syntax, std::string(storage::mediaType(*syntax))};
}

AnswerFormat resultsFormat(std::string_view accept, std::string_view formatParam) {
  std::optional<results::Format> format;
  if (!formatParam.empty()) format = results::parseFormat(formatParam);
  if (!format) format = results::negotiateFormat(accept);
  if (!format)
    throw ProtocolError(406, "no acceptable results format (offer: JSON, XML, CSV, TSV)");
  std::string type(results::mediaType(*format));
  if (*format == results::Format::Csv || *format == results::Format::Tsv) type += "; charset=utf-8";
  return {*format, std::move(type)};
}

}  // namespace

AnswerFormat negotiateAnswer(AnswerKind kind, std::string_view accept,
                             std::string_view formatParam) {
  return kind == AnswerKind::Graph ? graphFormat(accept, formatParam)
                                   : resultsFormat(accept, formatParam);
}

storage::RdfSyntax bodySyntax(std::string_view mediaType) {
  if (mediaType.empty()) throw ProtocolError(415, "the body needs a Content-Type");
  if (auto s = storage::syntaxFromMediaType(mediaType)) return *s;
  if (mediaType == "text/plain") return storage::RdfSyntax::NTriples;
  throw ProtocolError(415, "unsupported Content-Type '" + std::string(mediaType) +
                               "' (use text/turtle, application/n-triples, "
                               "application/n-quads or application/trig)");
}

}  // namespace rkg::server
