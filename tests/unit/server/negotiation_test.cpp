// SPDX-License-Identifier: MIT
// Content negotiation: answer formats by kind, Accept and the format parameter; body syntaxes.
#include "server/negotiation.h"

#include <gtest/gtest.h>

#include "server/protocol.h"

using namespace rkg::server;
using rkg::query::results::Format;
using rkg::storage::RdfSyntax;

namespace {
Format results(std::string_view accept, std::string_view format = {}) {
  return std::get<Format>(negotiateAnswer(AnswerKind::Solutions, accept, format).format);
}
RdfSyntax graph(std::string_view accept, std::string_view format = {}) {
  return std::get<RdfSyntax>(negotiateAnswer(AnswerKind::Graph, accept, format).format);
}
int refusal(AnswerKind kind, std::string_view accept) {
  try {
    negotiateAnswer(kind, accept);
  } catch (const ProtocolError& e) {
    return e.status;
  }
  return 0;
}
}  // namespace

TEST(Negotiation, ResultsByAcceptAndFormat) {
  EXPECT_EQ(results(""), Format::Json);
  EXPECT_EQ(results("text/csv"), Format::Csv);
  EXPECT_EQ(results("text/csv", "tsv"), Format::Tsv);
  EXPECT_EQ(results("text/csv", "ttl"), Format::Csv);  // names no results format: Accept decides
  EXPECT_EQ(negotiateAnswer(AnswerKind::Boolean, "text/csv").contentType,
            "text/csv; charset=utf-8");
  EXPECT_EQ(refusal(AnswerKind::Solutions, "image/png"), 406);
}

TEST(Negotiation, GraphsByAcceptAndFormat) {
  EXPECT_EQ(graph(""), RdfSyntax::Turtle);
  EXPECT_EQ(graph("application/n-triples"), RdfSyntax::NTriples);
  EXPECT_EQ(graph("text/plain"), RdfSyntax::NTriples);  // N-Triples' old media type
  EXPECT_EQ(graph("text/turtle", "nq"), RdfSyntax::NQuads);
  EXPECT_EQ(graph("application/trig", "json"), RdfSyntax::TriG);
  EXPECT_EQ(negotiateAnswer(AnswerKind::Graph, "application/n-quads").contentType,
            "application/n-quads");
  EXPECT_EQ(refusal(AnswerKind::Graph, "application/sparql-results+json"), 406);
}

TEST(Negotiation, BodySyntaxes) {
  EXPECT_EQ(bodySyntax("text/turtle"), RdfSyntax::Turtle);
  EXPECT_EQ(bodySyntax("text/plain"), RdfSyntax::NTriples);
  EXPECT_EQ(bodySyntax("application/trig"), RdfSyntax::TriG);
  for (const char* bad : {"", "application/json"}) {
    try {
      bodySyntax(bad);
      ADD_FAILURE() << bad;
    } catch (const ProtocolError& e) {
      EXPECT_EQ(e.status, 415) << bad;
    }
  }
}
