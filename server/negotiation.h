// SPDX-License-Identifier: MIT
// Content negotiation, in one place: which format an answer is written in, and which RDF
// syntax a request body is read as.
#pragma once

#include <string>
#include <string_view>
#include <variant>

#include "query/results/format.h"
#include "server/query_service.h"
#include "storage/rdf_syntax.h"

namespace rkg::server {

/// How an answer is written: a results format (SELECT, ASK) or an RDF syntax (CONSTRUCT,
/// DESCRIBE, a graph of the Graph Store), with the Content-Type to send.
struct AnswerFormat {
  std::variant<query::results::Format, storage::RdfSyntax> format;
  std::string contentType;
};

/// The format for an answer of `kind`: the `format` parameter when it names one of the answer's
/// formats (json, xml, csv, tsv, nt, ttl, nq, trig or a media type), else the Accept header's
/// preference (text/plain is N-Triples' old type). Throws ProtocolError 406 when none fits.
AnswerFormat negotiateAnswer(AnswerKind kind, std::string_view accept,
                             std::string_view formatParam = {});

/// The RDF syntax of a request body by its media type (text/plain read as N-Triples). Throws
/// ProtocolError 415 for a missing or unsupported type.
storage::RdfSyntax bodySyntax(std::string_view mediaType);

}  // namespace rkg::server
