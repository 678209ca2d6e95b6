// SPDX-License-Identifier: MIT
// The results readers: round trips through the writers, format details, errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "query/results/compare.h"
#include "query/results/reader.h"
#include "query/results/writer.h"

namespace rkg::query::results {
namespace {

namespace vocab = storage::vocab;

/// A table with every kind of term and the awkward strings the formats must carry.
QueryResult richTable(bool xmlSafe) {
  QueryResult r;
  r.table.variables = {"s", "o", "extra"};
  auto add = [&](std::optional<Term> a, std::optional<Term> b, std::optional<Term> c) {
    r.table.rows.push_back({std::move(a), std::move(b), std::move(c)});
  };
  add(Term::iri("http://example.org/a"), Term::literal("plain"),
      Term::literal("42", vocab::kXsdInteger));
  add(Term::blank("b0"), Term::langLiteral("chat", "fr"), std::nullopt);
  add(std::nullopt, std::nullopt, std::nullopt);
  add(Term::iri("http://example.org/é?q=1&r=<2>"),
      Term::literal("x,\"y\"\n\ttab\\", "http://ex/dt"), Term::literal("1.0e6", vocab::kXsdDouble));
  add(Term::blank("b1"), Term::literal("unicode: é € 😀 \u2028"),
      Term::literal("-01", vocab::kXsdInteger));
  add(Term::iri("urn:x"), Term::literal(""), Term::literal(".5", vocab::kXsdDecimal));
  add(Term::blank("b0"), Term::literal("cr\r\nlf"), Term::literal("true", vocab::kXsdBoolean));
  add(Term::iri("http://example.org/a"), Term::langLiteral("Hallo", "de-CH-1996"),
      Term::literal("5", vocab::kXsdDecimal));
  if (!xmlSafe)
    add(Term::iri("http://example.org/c"), Term::literal(std::string("nul\0 \x01 \x1f", 8)),
        std::nullopt);
  return r;
}

QueryResult roundTrip(const QueryResult& r, Format f) { return readResults(serialize(r, f), f); }

TEST(ResultsRoundTrip, JsonIsExact) {
  QueryResult r = richTable(false);
  EXPECT_EQ(roundTrip(r, Format::Json), r);
}

TEST(ResultsRoundTrip, XmlIsExact) {
  QueryResult r = richTable(true);
  EXPECT_EQ(roundTrip(r, Format::Xml), r);
}

TEST(ResultsRoundTrip, TsvIsExact) {
  QueryResult r = richTable(false);
  EXPECT_EQ(roundTrip(r, Format::Tsv), r);
}

TEST(ResultsRoundTrip, CsvKeepsTheCsvProjection) {
  QueryResult r = richTable(false);
  QueryResult back = roundTrip(r, Format::Csv);
  EXPECT_EQ(back.table, csvProjection(r.table));
  std::string why;
  EXPECT_TRUE(equivalent(r, back, compareOptionsFor(Format::Csv, true), &why)) << why;
}

TEST(ResultsRoundTrip, AskInEveryFormat) {
  for (Format f : {Format::Json, Format::Xml, Format::Csv, Format::Tsv}) {
    for (bool b : {true, false}) {
      QueryResult r;
      r.boolean = b;
      QueryResult back = roundTrip(r, f);
      ASSERT_TRUE(back.boolean.has_value()) << shortName(f);
      EXPECT_EQ(*back.boolean, b) << shortName(f);
    }
  }
}

TEST(ResultsRoundTrip, EmptyTables) {
  for (Format f : {Format::Json, Format::Xml, Format::Csv, Format::Tsv}) {
    QueryResult r;
    r.table.variables = {"x", "y"};
    EXPECT_EQ(roundTrip(r, f), r) << shortName(f);
    QueryResult none;  // no variables, one empty solution (SELECT * {})
    none.table.rows.emplace_back();
    EXPECT_EQ(roundTrip(none, f), none) << shortName(f);
  }
}

TEST(ResultsRoundTrip, ManyRowsThroughChunks) {
  QueryResult r;
  r.table.variables = {"i", "label"};
  for (int i = 0; i < 3000; ++i)
    r.table.rows.push_back({Term::literal(std::to_string(i), vocab::kXsdInteger),
                            Term::langLiteral("row " + std::to_string(i), "en")});
  for (Format f : {Format::Json, Format::Xml, Format::Tsv}) {
    std::string streamed;
    auto w = makeWriter(
        f, [&](std::string_view c) { streamed += c; }, WriterOptions{1000});
    replay(r, *w);
    EXPECT_EQ(readResults(streamed, f), r) << shortName(f);
  }
}

TEST(JsonReader, OlderFormsAndLinks) {
  auto r = readJsonResults(R"({
    "head": {"vars": ["a", "b", "c"], "link": ["http://example.org/meta"]},
    "results": {"ordered": true, "bindings": [
      {"a": {"type": "typed-literal", "value": "1", "datatype": "http://www.w3.org/2001/XMLSchema#integer"},
       "b": {"type": "literal", "value": "x", "xml:lang": "en",
             "datatype": "http://www.w3.org/1999/02/22-rdf-syntax-ns#langString"},
       "c": {"type": "literal", "value": "\ud83d\ude00 \u00e9"}}
    ]}})");
  ASSERT_EQ(r.table.rows.size(), 1u);
  EXPECT_EQ(r.table.rows[0][0], Term::literal("1", vocab::kXsdInteger));
  EXPECT_EQ(r.table.rows[0][1], Term::langLiteral("x", "en"));
  EXPECT_EQ(r.table.rows[0][2], Term::literal("😀 é"));
  EXPECT_EQ(r.links, std::vector<std::string>{"http://example.org/meta"});
  EXPECT_TRUE(r.ordered);
  EXPECT_EQ(r.table.rows[0][2]->datatype, vocab::kXsdString);
}

TEST(JsonReader, Errors) {
  auto fails = [](std::string_view text) {
    try {
      readJsonResults(text);
    } catch (const ResultsParseError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(fails("{\"head\":{\"vars\":[\"x\"]},\n\"results\":{\"bindings\":[ { ]}}"), "");
  try {
    readJsonResults("{\"head\":{},\n  \"results\": [}");
    FAIL();
  } catch (const ResultsParseError& e) {
    EXPECT_EQ(e.line, 2u);
  }
  EXPECT_NE(
      fails(R"({"head":{"vars":["x"]},"results":{"bindings":[{"y":{"type":"uri","value":"a"}}]}})"),
      "");
  EXPECT_NE(
      fails(
          R"({"head":{"vars":["x"]},"results":{"bindings":[{"x":{"type":"triple","value":"a"}}]}})"),
      "");
  EXPECT_NE(fails(R"({"head":{"vars":["x"]},"results":{"bindings":[{"x":{"type":"uri"}}]}})"), "");
  EXPECT_NE(fails(R"({"head":{"vars":["x","x"]},"results":{"bindings":[]}})"), "");
  EXPECT_NE(
      fails(
          R"({"head":{"vars":["x"]},"results":{"bindings":[{"x":{"type":"literal","value":"a","datatype":"http://www.w3.org/1999/02/22-rdf-syntax-ns#langString"}}]}})"),
      "");
  EXPECT_NE(fails(R"({"head":{},"boolean":"yes"})"), "");
  EXPECT_NE(fails(R"({"head":{}})"), "");
  EXPECT_NE(fails(R"([1,2])"), "");
  EXPECT_NE(
      fails(
          R"({"head":{"vars":["x"]},"results":{"bindings":[{"x":{"type":"literal","value":"\ud800"}}]}})"),
      "");
}

TEST(XmlReader, DetailsOfTheFormat) {
  auto r = readXmlResults(R"(<?xml version="1.0"?>
<!-- a comment -->
<sparql xmlns="http://www.w3.org/2005/sparql-results#" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <head>
    <variable name="x"/><variable name="y"/><variable name="z"/>
    <link href="meta.rq"/>
  </head>
  <results ordered="true" distinct="false">
    <result>
      <binding name="x"> <uri> http://example.org/a </uri> </binding>
      <binding name="y"><literal xml:lang="en">  spaced &amp; &lt;escaped&gt; &#233;&#x1F600; </literal></binding>
      <binding name="z"><literal
          datatype="http://www.w3.org/2001/XMLSchema#date">2010-01-10</literal></binding>
    </result>
    <result>
      <binding name="x"><bnode>r1</bnode></binding>
      <binding name="y"><literal><![CDATA[<cdata>]]></literal></binding>
    </result>
    <result><binding name="z"><literal></literal></binding></result>
  </results>
</sparql>)");
  ASSERT_EQ(r.table.variables, (std::vector<std::string>{"x", "y", "z"}));
  ASSERT_EQ(r.table.rows.size(), 3u);
  EXPECT_EQ(r.table.rows[0][0], Term::iri("http://example.org/a"));
  EXPECT_EQ(r.table.rows[0][1], Term::langLiteral("  spaced & <escaped> é😀 ", "en"));
  EXPECT_EQ(r.table.rows[0][2],
            Term::literal("2010-01-10", "http://www.w3.org/2001/XMLSchema#date"));
  EXPECT_EQ(r.table.rows[1][0], Term::blank("r1"));
  EXPECT_EQ(r.table.rows[1][1], Term::literal("<cdata>"));
  EXPECT_EQ(r.table.rows[1][2], std::nullopt);
  EXPECT_EQ(r.table.rows[2][2], Term::literal(""));
  EXPECT_TRUE(r.ordered);
  EXPECT_EQ(r.links, std::vector<std::string>{"meta.rq"});
}

TEST(XmlReader, NoNamespaceAndBoolean) {
  auto r = readXmlResults("<sparql><head/><boolean> false </boolean></sparql>");
  ASSERT_TRUE(r.boolean);
  EXPECT_FALSE(*r.boolean);
}

TEST(XmlReader, Errors) {
  auto fails = [](std::string_view text) {
    try {
      readXmlResults(text);
    } catch (const ResultsParseError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string ns = "<sparql xmlns='http://www.w3.org/2005/sparql-results#'>";
  EXPECT_NE(fails(""), "");
  EXPECT_NE(fails("<sparql><head></sparql>"), "");  // not well-formed
  EXPECT_NE(fails("<other/>"), "");
  EXPECT_NE(fails(ns + "<head/></sparql>"), "");  // neither results nor boolean
  EXPECT_NE(fails(ns + "<head><variable name='x'/></head><results><result>"
                       "<binding name='y'><uri>a</uri></binding></result></results></sparql>"),
            "");
  EXPECT_NE(
      fails(ns +
            "<head><variable name='x'/></head><results><result>"
            "<binding name='x'><uri>a</uri><uri>b</uri></binding></result></results></sparql>"),
      "");
  EXPECT_NE(fails(ns + "<head/><boolean>maybe</boolean></sparql>"), "");
  EXPECT_NE(fails(ns + "<head><variable name='x'/></head><results><result><binding name='x'>"
                       "<literal datatype='http://www.w3.org/1999/02/22-rdf-syntax-ns#langString'>"
                       "a</literal></binding></result></results></sparql>"),
            "");
  EXPECT_NE(
      fails(ns +
            "<head><variable name='x'/></head><results><result>"
            "<binding name='x'><literal>a<b/></literal></binding></result></results></sparql>"),
      "");
  std::string where = fails(ns + "\n<head>\n<variable/></head></sparql>");
  EXPECT_NE(where.find("line 3"), std::string::npos) << where;
}

TEST(CsvReader, QuotingLineEndsAndBlankNodes) {
  auto r = readCsvResults(
      "a,b,c\n"
      "\"multi\r\nline\",\"with \"\"quotes\"\"\",_:x\r\n"
      ",\"\",plain\n"
      "http://example.org/,\"a,b\",\"_:notquoted\"");
  ASSERT_EQ(r.table.variables, (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_EQ(r.table.rows.size(), 3u);
  EXPECT_EQ(r.table.rows[0][0], Term::literal("multi\r\nline"));
  EXPECT_EQ(r.table.rows[0][1], Term::literal("with \"quotes\""));
  EXPECT_EQ(r.table.rows[0][2], Term::blank("x"));
  EXPECT_EQ(r.table.rows[1][0], std::nullopt);
  EXPECT_EQ(r.table.rows[1][1], Term::literal(""));
  EXPECT_EQ(r.table.rows[2][0], Term::literal("http://example.org/"));
  EXPECT_EQ(r.table.rows[2][1], Term::literal("a,b"));
  EXPECT_EQ(r.table.rows[2][2], Term::blank("notquoted"));
}

TEST(CsvReader, Errors) {
  EXPECT_THROW(readCsvResults(""), ResultsParseError);
  EXPECT_THROW(readCsvResults("a,b\n1\n"), ResultsParseError);
  EXPECT_THROW(readCsvResults("a,b\n\"open,2\n"), ResultsParseError);
  EXPECT_THROW(readCsvResults("a,a\n"), ResultsParseError);
  EXPECT_THROW(readCsvResults("a,b\n\"x\"y,2\n"), ResultsParseError);
  try {
    readCsvResults("a,b\n1,2\n3\n");
    FAIL();
  } catch (const ResultsParseError& e) {
    EXPECT_EQ(e.line, 3u);
  }
}

TEST(TsvReader, TermSyntax) {
  auto r = readTsvResults(
      "?a\t$b\t?c\n"
      "<http://ex/\\u00E9>\t\"esc \\t\\n\\\"\\\\ \\u00e9 \\U0001F600\"\t'single'\n"
      "_:b1\t\"chat\"@fr\t\"x\"^^<http://ex/dt>\n"
      "42\t-1.5\t1.0e6\n"
      "true\t\t\"\"\"long \"quoted\" \"\"\"\r\n"
      " <http://ex/spaced> \t.5\tfalse\n");
  ASSERT_EQ(r.table.variables, (std::vector<std::string>{"a", "b", "c"}));
  ASSERT_EQ(r.table.rows.size(), 5u);
  EXPECT_EQ(r.table.rows[0][0], Term::iri("http://ex/é"));
  EXPECT_EQ(r.table.rows[0][1], Term::literal("esc \t\n\"\\ é 😀"));
  EXPECT_EQ(r.table.rows[0][2], Term::literal("single"));
  EXPECT_EQ(r.table.rows[1][0], Term::blank("b1"));
  EXPECT_EQ(r.table.rows[1][1], Term::langLiteral("chat", "fr"));
  EXPECT_EQ(r.table.rows[1][2], Term::literal("x", "http://ex/dt"));
  EXPECT_EQ(r.table.rows[2][0], Term::literal("42", vocab::kXsdInteger));
  EXPECT_EQ(r.table.rows[2][1], Term::literal("-1.5", vocab::kXsdDecimal));
  EXPECT_EQ(r.table.rows[2][2], Term::literal("1.0e6", vocab::kXsdDouble));
  EXPECT_EQ(r.table.rows[3][0], Term::literal("true", vocab::kXsdBoolean));
  EXPECT_EQ(r.table.rows[3][1], std::nullopt);
  EXPECT_EQ(r.table.rows[3][2], Term::literal("long \"quoted\" "));
  EXPECT_EQ(r.table.rows[4][0], Term::iri("http://ex/spaced"));
  EXPECT_EQ(r.table.rows[4][1], Term::literal(".5", vocab::kXsdDecimal));
}

TEST(TsvReader, Errors) {
  auto fails = [](std::string_view text) {
    try {
      readTsvResults(text);
    } catch (const ResultsParseError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(fails(""), "");
  EXPECT_NE(fails("?a\t?b\n<x>\n"), "");
  EXPECT_NE(fails("?a\nbare\n"), "");
  EXPECT_NE(fails("?a\n\"unterminated\n"), "");
  EXPECT_NE(fails("?a\n<http://ex/a b>\n"), "");
  EXPECT_NE(fails("?a\n\"\\ud800\"\n"), "");
  EXPECT_NE(fails("?a\n\"x\"^^xsd:string\n"), "");
  EXPECT_NE(fails("?a\n\"x\" junk\n"), "");
  EXPECT_NE(fails("?a\t?a\n"), "");
  std::string where = fails("?a\n<ok>\n  \"bad\\q\"\n");
  EXPECT_NE(where.find("line 3"), std::string::npos) << where;
}

TEST(RdfResultSet, FromTriples) {
  const std::string rs = "http://www.w3.org/2001/sw/DataAccess/tests/result-set#";
  auto I = [&](const std::string& local) { return Term::iri(rs + local); };
  std::vector<Triple> t = {
      {Term::blank("set"), Term::iri(std::string(vocab::kRdfType)), I("ResultSet")},
      {Term::blank("set"), I("resultVariable"), Term::literal("x")},
      {Term::blank("set"), I("resultVariable"), Term::literal("y")},
      {Term::blank("set"), I("solution"), Term::blank("s1")},
      {Term::blank("set"), I("solution"), Term::blank("s2")},
      {Term::blank("s1"), I("index"), Term::literal("2", vocab::kXsdInteger)},
      {Term::blank("s1"), I("binding"), Term::blank("b1")},
      {Term::blank("b1"), I("variable"), Term::literal("x")},
      {Term::blank("b1"), I("value"), Term::iri("http://ex/one")},
      {Term::blank("s2"), I("index"), Term::literal("1", vocab::kXsdInteger)},
      {Term::blank("s2"), I("binding"), Term::blank("b2")},
      {Term::blank("b2"), I("variable"), Term::literal("y")},
      {Term::blank("b2"), I("value"), Term::blank("v")},
  };
  auto r = resultSetFromTriples(t);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->ordered);
  ASSERT_EQ(r->table.rows.size(), 2u);
  EXPECT_EQ(r->table.rows[0][1], Term::blank("v"));  // index 1 first
  EXPECT_EQ(r->table.rows[0][0], std::nullopt);
  EXPECT_EQ(r->table.rows[1][0], Term::iri("http://ex/one"));

  std::vector<Triple> ask = {
      {Term::blank("set"), Term::iri(std::string(vocab::kRdfType)), I("ResultSet")},
      {Term::blank("set"), I("boolean"), Term::literal("true", vocab::kXsdBoolean)}};
  auto a = resultSetFromTriples(ask);
  ASSERT_TRUE(a && a->boolean);
  EXPECT_TRUE(*a->boolean);

  std::vector<Triple> graph = {
      {Term::iri("http://ex/s"), Term::iri("http://ex/p"), Term::literal("o")}};
  EXPECT_EQ(resultSetFromTriples(graph), std::nullopt);
}

TEST(RdfResultSet, TurtleFile) {
  auto dir = std::filesystem::temp_directory_path() / "rkg_results_reader_test";
  std::filesystem::create_directories(dir);
  auto path = (dir / "rs.ttl").string();
  std::ofstream(path) << R"(@prefix rs: <http://www.w3.org/2001/sw/DataAccess/tests/result-set#> .
[] a rs:ResultSet ; rs:resultVariable "g", "n" ;
   rs:solution [ rs:binding [ rs:variable "g" ; rs:value <relative.ttl> ] ;
                 rs:binding [ rs:variable "n" ; rs:value 3 ] ] .
)";
  QueryResult r = readResultsFile(path);
  ASSERT_EQ(r.table.rows.size(), 1u);
  EXPECT_EQ(r.table.rows[0][r.table.column("g")],
            Term::iri(fileIri((dir / "relative.ttl").string())));
  EXPECT_EQ(r.table.rows[0][r.table.column("n")], Term::literal("3", vocab::kXsdInteger));
  QueryResult based = readResultsFile(path, "http://example.org/base/");
  EXPECT_EQ(based.table.rows[0][based.table.column("g")],
            Term::iri("http://example.org/base/relative.ttl"));
  std::filesystem::remove_all(dir);
}

TEST(ReadResultsFile, ErrorsNameTheFile) {
  try {
    readResultsFile("/nonexistent/file.srx");
    FAIL();
  } catch (const ResultsParseError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/file.srx"), std::string::npos);
  }
}

}  // namespace
}  // namespace rkg::query::results
