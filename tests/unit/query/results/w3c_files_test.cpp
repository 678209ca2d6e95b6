// SPDX-License-Identifier: MIT
// The W3C SPARQL 1.1 suite's expected-results files: every one must parse, survive a trip
// through every writer, and the result-format tests' files must compare as the suite needs.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "query/results/compare.h"
#include "query/results/reader.h"
#include "query/results/writer.h"

namespace rkg::query::results {
namespace {

namespace fs = std::filesystem;
namespace vocab = storage::vocab;

fs::path suite() { return fs::path(RKG_W3C_DIR) / "sparql11"; }

std::vector<fs::path> filesWithExtension(const std::string& ext) {
  std::vector<fs::path> out;
  if (!fs::exists(suite())) return out;
  for (const auto& entry : fs::recursive_directory_iterator(suite()))
    if (entry.is_regular_file() && entry.path().extension() == ext) out.push_back(entry.path());
  std::sort(out.begin(), out.end());
  return out;
}

#define REQUIRE_SUITE()                                                    \
  if (!fs::exists(suite())) GTEST_SKIP() << "no W3C suite at " << suite(); \
  static_assert(true)

TEST(W3cResultFiles, EveryResultsFileParses) {
  REQUIRE_SUITE();
  std::map<std::string, std::size_t> counts;
  std::vector<std::string> failures;
  for (std::string ext : {".srx", ".srj", ".csv", ".tsv"}) {
    for (const fs::path& p : filesWithExtension(ext)) {
      ++counts[ext];
      try {
        QueryResult r = readResultsFile(p.string());
        for (const auto& row : r.table.rows) ASSERT_EQ(row.size(), r.table.variables.size());
      } catch (const std::exception& e) {
        failures.push_back(e.what());
      }
    }
  }
  EXPECT_GE(counts[".srx"], 300u);
  EXPECT_GE(counts[".srj"], 6u);
  EXPECT_GE(counts[".csv"], 3u);
  EXPECT_GE(counts[".tsv"], 3u);
  for (const auto& f : failures) ADD_FAILURE() << f;
}

TEST(W3cResultFiles, EveryResultsFileSurvivesEveryWriter) {
  REQUIRE_SUITE();
  std::size_t checked = 0;
  for (std::string ext : {".srx", ".srj", ".tsv"}) {
    for (const fs::path& p : filesWithExtension(ext)) {
      QueryResult r = readResultsFile(p.string());
      for (Format f : {Format::Json, Format::Xml, Format::Tsv, Format::Csv}) {
        QueryResult back = readResults(serialize(r, f), f);
        std::string why;
        CompareOptions o = compareOptionsFor(f, true);
        o.numericByValue = false;
        EXPECT_TRUE(equivalent(r, back, o, &why)) << p << " via " << shortName(f) << ": " << why;
        if (f != Format::Csv) {
          // Exact, labels included: the writers keep every term as it was.
          EXPECT_EQ(back.table, r.table) << p;
          EXPECT_EQ(back.boolean, r.boolean) << p;
        }
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 300u);
}

TEST(W3cResultFiles, RdfResultSets) {
  REQUIRE_SUITE();
  auto r = readResultsFile((suite() / "aggregates" / "agg-empty-group-count-graph.ttl").string());
  EXPECT_EQ(r.table.variables, (std::vector<std::string>{"g", "c"}));
  ASSERT_EQ(r.table.rows.size(), 2u);
  std::string singleton = fileIri((suite() / "aggregates" / "singleton.ttl").string());
  ResultTable expected{{"g", "c"},
                       {{Term::iri(singleton), Term::literal("0", vocab::kXsdInteger)},
                        {Term::iri(fileIri((suite() / "aggregates" / "pair.ttl").string())),
                         Term::literal("2", vocab::kXsdInteger)}}};
  std::string why;
  EXPECT_TRUE(equivalent(expected, r.table, false, &why)) << why;

  auto g = readResultsFile((suite() / "bindings" / "graph.ttl").string());
  EXPECT_EQ(g.table.rows.size(), 3u);
  // A CONSTRUCT test's expected graph is no result set.
  EXPECT_EQ(readRdfResultSetFile((suite() / "construct" / "constructwhere01result.ttl").string()),
            std::nullopt);
  EXPECT_THROW(readResultsFile((suite() / "construct" / "constructwhere01result.ttl").string()),
               ResultsParseError);
}

// What the engine returns for `SELECT * { ?s ?p ?o } ORDER BY ?s ?p ?o` on csv-tsv-res/data.ttl.
ResultTable csvtsv01Answer() {
  auto ex = [](const std::string& l) { return Term::iri("http://example.org/" + l); };
  return ResultTable{{"s", "p", "o"},
                     {{ex("s1"), ex("p1"), ex("s2")},
                      {ex("s2"), ex("p2"), Term::literal("foo")},
                      {ex("s3"), ex("p3"), Term::literal("bar", vocab::kXsdString)},
                      {ex("s4"), ex("p4"), Term::literal("4", vocab::kXsdInteger)},
                      {ex("s5"), ex("p5"), Term::literal("5.5", vocab::kXsdDecimal)},
                      {ex("s6"), ex("p6"), Term::blank("genid-o6")}}};
}

// The same query on data2.ttl (typed literals' corner cases).
ResultTable csvtsv03Answer() {
  auto ex = [](const std::string& l) { return Term::iri("http://example.org/" + l); };
  std::string xsd(vocab::kXsd);
  return ResultTable{
      {"s", "p", "o"},
      {{ex("s1"), ex("p1"), Term::literal("1", vocab::kXsdString)},
       {ex("s2"), ex("p2"), Term::literal("2.2", vocab::kXsdDecimal)},
       {ex("s3"), ex("p3"), Term::literal("-3", xsd + "negativeInteger")},
       {ex("s4"), ex("p4"), Term::literal("4,4", vocab::kXsdString)},
       {ex("s5"), ex("p5"), Term::literal("5,5", "http://example.org/myCustomDatatype")},
       {ex("s6"), ex("p6"), Term::literal("1.0E6", vocab::kXsdDouble)},
       {ex("s7"), ex("p7"), Term::literal("a7", xsd + "hexBinary")}}};
}

// `... OPTIONAL { ?o ?p2 ?o2 }` on data.ttl.
ResultTable csvtsv02Answer() {
  ResultTable t = csvtsv01Answer();
  t.variables = {"s", "p", "o", "p2", "o2"};
  for (auto& row : t.rows) row.resize(5);
  t.rows[0][3] = Term::iri("http://example.org/p2");
  t.rows[0][4] = Term::literal("foo");
  return t;
}

void expectMatches(const std::string& file, const ResultTable& answer, bool ordered) {
  fs::path p = suite() / "csv-tsv-res" / file;
  QueryResult expected = readResultsFile(p.string());
  auto format = *formatFromExtension(file);
  CompareOptions o = compareOptionsFor(format, ordered);
  std::string why;
  EXPECT_TRUE(equivalent(expected.table, answer, o, &why)) << file << ": " << why;
  // And what our own writer makes of the answer compares the same way.
  QueryResult ours = readResults(serialize(QueryResult{answer, {}, {}, false}, format), format);
  EXPECT_TRUE(equivalent(expected.table, ours.table, o, &why)) << file << " (ours): " << why;
}

TEST(W3cResultFiles, CsvTsvResultFormatTests) {
  REQUIRE_SUITE();
  for (bool ordered : {true, false}) {
    expectMatches("csvtsv01.csv", csvtsv01Answer(), ordered);
    expectMatches("csvtsv01.tsv", csvtsv01Answer(), ordered);
    expectMatches("csvtsv02.csv", csvtsv02Answer(), ordered);
    expectMatches("csvtsv02.tsv", csvtsv02Answer(), ordered);
    expectMatches("csvtsv03.csv", csvtsv03Answer(), ordered);
    expectMatches("csvtsv03.tsv", csvtsv03Answer(), ordered);
  }
  // tsv03 writes "1.0E6"^^xsd:double as 1.0e6: only a comparison by value accepts it.
  auto tsv03 = readResultsFile((suite() / "csv-tsv-res" / "csvtsv03.tsv").string());
  std::string why;
  EXPECT_FALSE(equivalent(tsv03.table, csvtsv03Answer(), true, &why));
  // A wrong lexical form is still caught through the CSV projection.
  ResultTable wrong = csvtsv03Answer();
  wrong.rows[1][2] = Term::literal("2.20", vocab::kXsdDecimal);
  auto csv03 = readResultsFile((suite() / "csv-tsv-res" / "csvtsv03.csv").string());
  EXPECT_FALSE(equivalent(csv03.table, wrong, compareOptionsFor(Format::Csv, true), &why));
  EXPECT_NE(why.find("2.20"), std::string::npos) << why;
}

TEST(W3cResultFiles, JsonResultFormatTests) {
  REQUIRE_SUITE();
  auto ex = [](const std::string& l) { return Term::iri("http://example.org/" + l); };
  ResultTable answer{{"s", "p", "o"},
                     {{ex("s1"), ex("p1"), ex("s2")},
                      {ex("s2"), ex("p2"), Term::literal("foo")},
                      {ex("s3"), ex("p2"), Term::literal("bar", vocab::kXsdString)},
                      {ex("s4"), ex("p4"), Term::literal("4", vocab::kXsdInteger)},
                      {ex("s5"), ex("p5"), Term::literal("5", vocab::kXsdDecimal)},
                      {ex("s6"), ex("p6"), Term::blank("x")}}};
  auto jsonres01 = readResultsFile((suite() / "json-res" / "jsonres01.srj").string());
  std::string why;
  EXPECT_TRUE(equivalent(jsonres01.table, answer, compareOptionsFor(Format::Json, true), &why))
      << why;
  auto t = readResultsFile((suite() / "json-res" / "jsonres03.srj").string());
  auto f = readResultsFile((suite() / "json-res" / "jsonres04.srj").string());
  ASSERT_TRUE(t.boolean && f.boolean);
  EXPECT_TRUE(*t.boolean);
  EXPECT_FALSE(*f.boolean);
}

}  // namespace
}  // namespace rkg::query::results
