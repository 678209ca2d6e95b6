// SPDX-License-Identifier: MIT
// Format names, media types and Accept-header negotiation.
#include <gtest/gtest.h>

#include <array>

#include "query/results/format.h"

namespace rkg::query::results {
namespace {

constexpr std::string_view kJson = "application/sparql-results+json";
constexpr std::string_view kXml = "application/sparql-results+xml";
constexpr std::string_view kCsv = "text/csv";
constexpr std::string_view kTsv = "text/tab-separated-values";
constexpr std::array<std::string_view, 4> kFour = {kJson, kXml, kCsv, kTsv};

std::optional<std::string_view> pick(std::string_view accept) { return negotiate(accept, kFour); }

TEST(ResultsFormat, NamesAndMediaTypes) {
  for (Format f : {Format::Json, Format::Xml, Format::Csv, Format::Tsv}) {
    EXPECT_EQ(formatFromName(shortName(f)), f);
    EXPECT_EQ(formatFromMediaType(mediaType(f)), f);
    EXPECT_EQ(formatFromExtension("dir/file" + std::string(fileExtension(f))), f);
    EXPECT_EQ(parseFormat(shortName(f)), f);
    EXPECT_EQ(parseFormat(mediaType(f)), f);
  }
  EXPECT_EQ(formatFromName("JSON"), Format::Json);
  EXPECT_EQ(formatFromName("srx"), Format::Xml);
  EXPECT_EQ(formatFromName("table"), std::nullopt);
  EXPECT_EQ(formatFromMediaType("application/json"), Format::Json);
  EXPECT_EQ(formatFromMediaType("text/xml"), Format::Xml);
  EXPECT_EQ(formatFromMediaType("Text/CSV; charset=utf-8"), Format::Csv);
  EXPECT_EQ(formatFromMediaType("text/turtle"), std::nullopt);
  EXPECT_EQ(formatFromExtension("a.b/results"), std::nullopt);
  EXPECT_EQ(formatFromExtension("x.SRJ"), Format::Json);
  EXPECT_EQ(mediaType(Format::Tsv), kTsv);
}

TEST(ResultsNegotiation, EmptyOrAbsentHeaderTakesServerPreference) {
  EXPECT_EQ(pick(""), kJson);
  EXPECT_EQ(pick("   "), kJson);
  EXPECT_EQ(pick("*/*"), kJson);
  EXPECT_EQ(pick(",,,"), kJson);  // nothing parseable: as if absent
}

TEST(ResultsNegotiation, ExactTypes) {
  EXPECT_EQ(pick(kXml), kXml);
  EXPECT_EQ(pick("text/csv"), kCsv);
  EXPECT_EQ(pick("TEXT/Tab-Separated-Values"), kTsv);
  EXPECT_EQ(pick("application/sparql-results+json; charset=utf-8"), kJson);
}

TEST(ResultsNegotiation, QValues) {
  EXPECT_EQ(pick("text/csv;q=0.5, application/sparql-results+xml"), kXml);
  EXPECT_EQ(pick("text/csv;q=0.9, application/sparql-results+xml;q=0.8"), kCsv);
  EXPECT_EQ(pick("application/*;q=0.2, application/sparql-results+xml;q=0.8, */*;q=0.1"), kXml);
  EXPECT_EQ(pick("text/csv ; q=1.0 , text/tab-separated-values;q=0.999"), kCsv);
  // q=0 rules a type out even when a wildcard would accept it.
  EXPECT_EQ(pick("application/sparql-results+json;q=0, */*"), kXml);
  EXPECT_EQ(negotiate("text/csv;q=0, */*;q=1", std::array<std::string_view, 1>{kCsv}),
            std::nullopt);
  // A malformed q counts as 0.
  EXPECT_EQ(pick("text/csv;q=abc, text/tab-separated-values;q=0.1"), kTsv);
  // q past 1 is clamped, not preferred over 1: the tie goes to the server's order.
  EXPECT_EQ(pick("text/csv;q=7, application/sparql-results+xml"), kXml);
}

TEST(ResultsNegotiation, WildcardsAndSpecificity) {
  EXPECT_EQ(pick("text/*"), kCsv);
  EXPECT_EQ(pick("text/*;q=0.5, application/*;q=0.4"), kCsv);
  // Equal q: the client's explicit type beats a wildcard match of an earlier candidate.
  EXPECT_EQ(pick("text/tab-separated-values, */*"), kTsv);
  EXPECT_EQ(pick("*/*;q=0.1, text/tab-separated-values;q=0.1, text/csv;q=0.05"), kTsv);
  // The most specific range decides a type's quality.
  EXPECT_EQ(pick("text/*;q=0.9, text/csv;q=0.1"), kTsv);
  EXPECT_EQ(pick("*"), kJson);
}

TEST(ResultsNegotiation, NothingAcceptable) {
  EXPECT_EQ(pick("image/png"), std::nullopt);
  EXPECT_EQ(pick("text/html, application/xhtml+xml;q=0.9"), std::nullopt);
  EXPECT_EQ(negotiate("*/*", std::span<const std::string_view>()), std::nullopt);
}

TEST(ResultsNegotiation, QuotedParametersAndQuality) {
  EXPECT_EQ(pick("text/csv;foo=\"a,b\";q=0.3, application/sparql-results+xml;q=0.2"), kCsv);
  EXPECT_DOUBLE_EQ(quality("text/csv;q=0.3, */*;q=0.1", kCsv), 0.3);
  EXPECT_DOUBLE_EQ(quality("text/csv;q=0.3, */*;q=0.1", kJson), 0.1);
  EXPECT_DOUBLE_EQ(quality("text/csv", kJson), 0.0);
  EXPECT_DOUBLE_EQ(quality("", kJson), 1.0);
  auto ranges = parseAccept("text/csv;charset=UTF-8;q=0.5;ext=1, */*");
  ASSERT_EQ(ranges.size(), 2u);
  EXPECT_EQ(ranges[0].type, "text");
  EXPECT_EQ(ranges[0].subtype, "csv");
  EXPECT_DOUBLE_EQ(ranges[0].q, 0.5);
  ASSERT_EQ(ranges[0].params.size(), 1u);
  EXPECT_EQ(ranges[0].params[0].second, "utf-8");
}

TEST(ResultsNegotiation, FormatsWithAliases) {
  EXPECT_EQ(negotiateFormat(""), Format::Json);
  EXPECT_EQ(negotiateFormat("application/json"), Format::Json);
  EXPECT_EQ(negotiateFormat("application/xml"), Format::Xml);
  EXPECT_EQ(negotiateFormat("text/xml;q=0.9, text/csv;q=0.8"), Format::Xml);
  EXPECT_EQ(negotiateFormat("text/tab-separated-values"), Format::Tsv);
  EXPECT_EQ(negotiateFormat("text/html"), std::nullopt);
  // A browser's header: only the wildcard matches, so the server's first choice.
  EXPECT_EQ(negotiateFormat("text/html,application/xhtml+xml,application/xml;q=0.9,*/*;q=0.8"),
            Format::Xml);
}

}  // namespace
}  // namespace rkg::query::results
