// SPDX-License-Identifier: MIT
// Hostile query shapes (issue 20): long flat chains, wide unions, long property paths, deep
// nesting. Each gets a correct answer or a LimitExceeded / DeadlineExceeded naming what was
// hit, never a stack overflow, and none runs past its deadline.
#include <chrono>
#include <string>

#include "eval_fixture.h"

namespace rkg::query::testing {
namespace {

using Clock = std::chrono::steady_clock;

std::string repeat(std::string_view unit, std::size_t n, std::string_view sep) {
  std::string s;
  s.reserve((unit.size() + sep.size()) * n);
  for (std::size_t i = 0; i < n; ++i) {
    if (i) s += sep;
    s += unit;
  }
  return s;
}

class LimitsTest : public EngineFixture {
 protected:
  void SetUp() override {
    load(R"(@prefix : <http://ex/> .
      :a :p :b . :b :p :c . :c :p :d . :d :p :a .)");  // a cycle of four
  }
  QueryOptions withDeadline(std::chrono::seconds s = std::chrono::seconds(20)) {
    QueryOptions o;
    o.deadline = Clock::now() + s;
    return o;
  }
  // The query fails with LimitExceeded naming max-query-depth and its value.
  void expectTooDeep(const std::string& sparql) {
    try {
      run(sparql, withDeadline());
      ADD_FAILURE() << "no LimitExceeded for " << sparql.substr(0, 80);
    } catch (const LimitExceeded& e) {
      EXPECT_EQ(e.limit, "max-query-depth");
      EXPECT_EQ(e.value, 400u);
      EXPECT_NE(std::string(e.what()).find("max-query-depth = 400"), std::string::npos) << e.what();
    }
  }
  std::size_t rows(const std::string& sparql) {
    return run(sparql, withDeadline()).result().table.rows.size();
  }
};

TEST_F(LimitsTest, LongExpressionChainsAreRefused) {
  expectTooDeep("SELECT * WHERE { FILTER(" + repeat("1", 10000, "+") + ") }");
  expectTooDeep("SELECT * WHERE { FILTER(" + repeat("true", 10000, " && ") + ") }");
  expectTooDeep("SELECT * WHERE { FILTER(" + repeat("false", 10000, " || ") + ") }");
  expectTooDeep("SELECT * WHERE { FILTER(" + repeat("2", 10000, "*") + " > 1) }");
  expectTooDeep("SELECT * WHERE { FILTER(1 " + repeat("+1 -1", 5000, " ") + ") }");
  expectTooDeep("SELECT * WHERE { FILTER(" + std::string(10000, '(') + "1" +
                std::string(10000, ')') + ") }");
}

TEST_F(LimitsTest, ChainsUnderTheLimitAreEvaluated) {
  CollectingSink s = run("SELECT (" + repeat("1", 300, "+") + " AS ?n) WHERE {}", withDeadline());
  ASSERT_EQ(s.result().table.rows.size(), 1u);
  EXPECT_EQ(s.result().table.rows[0][0]->value, "300");
  EXPECT_EQ(rows("SELECT * WHERE { FILTER(" + repeat("true", 300, " && ") + ") }"), 1u);
  EXPECT_EQ(rows("SELECT * WHERE { FILTER(" + repeat("false", 300, " || ") + ") }"), 0u);
}

TEST_F(LimitsTest, WideUnionsAndLongGroupsAreRefused) {
  expectTooDeep("SELECT * WHERE { " + repeat("{}", 10000, " UNION ") + " }");
  expectTooDeep("SELECT * WHERE { " + repeat("OPTIONAL { ?s ?p ?o }", 10000, " ") + " }");
  std::string binds;
  for (int i = 0; i < 10000; ++i)
    binds += "BIND(" + std::to_string(i) + " AS ?v" + std::to_string(i) + ") ";
  expectTooDeep("SELECT * WHERE { " + binds + "}");
  std::string exprs;
  for (int i = 0; i < 10000; ++i)
    exprs += "(" + std::to_string(i) + " AS ?v" + std::to_string(i) + ") ";
  expectTooDeep("SELECT " + exprs + "WHERE {}");
  expectTooDeep("SELECT * WHERE " + std::string(10000, '{') + std::string(10000, '}'));
}

TEST_F(LimitsTest, UnionsUnderTheLimitAreEvaluated) {
  std::string branches;
  for (int i = 0; i < 300; ++i) {
    if (i) branches += " UNION ";
    branches += "{ BIND(" + std::to_string(i) + " AS ?x) }";
  }
  EXPECT_EQ(rows("SELECT ?x WHERE { " + branches + " }"), 300u);
}

TEST_F(LimitsTest, LongSequencePathsAnswerQuickly) {
  const std::string p = "<http://ex/p>";
  // A sequence becomes one triple a step: every node has a path of any length (the cycle).
  EXPECT_EQ(rows("SELECT * WHERE { ?s " + repeat(p, 10000, "/") + " ?o }"), 4u);
  EXPECT_EQ(rows("SELECT * WHERE { ?s " + repeat(p, 30000, "/") + " ?o }"), 4u);
  EXPECT_EQ(rows("SELECT * WHERE { <http://ex/a> " + repeat(p, 30001, "/") + " ?o }"), 1u);
  EXPECT_EQ(rows("SELECT * WHERE { ?s " + repeat("<http://ex/q>", 30000, "/") + " ?o }"), 0u);
  // Inside a closure the sequence is evaluated as a path, step by step: 10,000 steps around
  // the cycle of four end where they started.
  EXPECT_EQ(rows("SELECT * WHERE { <http://ex/a> (" + repeat(p, 10000, "/") + ")* ?o }"), 1u);
  EXPECT_EQ(rows("SELECT * WHERE { <http://ex/a> (" + repeat(p, 10000, "/") + ")+ ?o }"), 1u);
  EXPECT_EQ(rows("SELECT * WHERE { <http://ex/a> (" + repeat(p, 3, "/") + ")+ ?o }"), 4u);
  EXPECT_EQ(rows("SELECT * WHERE { ?s (" + repeat(p, 2, "/") + ")+ <http://ex/d> }"), 2u);
  EXPECT_EQ(rows("SELECT * WHERE { ?s ^(" + repeat(p, 5001, "/") + ") <http://ex/a> }"), 1u);
  EXPECT_EQ(rows("SELECT * WHERE { <http://ex/a> (" + repeat(p, 10000, "|") + ") ?o }"), 10000u);
}

TEST_F(LimitsTest, TheDeadlineBoundsParsing) {
  QueryOptions late;
  late.deadline = Clock::now() - std::chrono::seconds(1);
  const std::string values = "SELECT * WHERE { VALUES ?x { " + repeat("1", 5000, " ") + " } }";
  EXPECT_THROW(run(values, late), DeadlineExceeded);
  EXPECT_EQ(rows(values), 5000u);
}

TEST_F(LimitsTest, TheLimitIsConfigurable) {
  QueryOptions o = withDeadline();
  o.maxDepth = 2000;
  CollectingSink s = run("SELECT (" + repeat("1", 1500, "+") + " AS ?n) WHERE {}", o);
  EXPECT_EQ(s.result().table.rows[0][0]->value, "1500");
  o.maxDepth = 10;
  EXPECT_THROW(run("SELECT * WHERE { FILTER(" + repeat("1", 20, "+") + ") }", o), LimitExceeded);
}

}  // namespace
}  // namespace rkg::query::testing
