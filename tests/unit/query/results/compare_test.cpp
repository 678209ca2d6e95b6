// SPDX-License-Identifier: MIT
// Result comparison: bags and sequences, duplicates, blank-node isomorphism, literal rules.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <random>

#include "query/results/compare.h"

namespace rkg::query::results {
namespace {

namespace vocab = storage::vocab;
using Cell = std::optional<Term>;

Cell I(const std::string& v) { return Term::iri("http://ex/" + v); }
Cell B(const std::string& v) { return Term::blank(v); }
Cell L(const std::string& v) { return Term::literal(v); }
Cell N(const std::string& v, std::string_view dt = vocab::kXsdInteger) {
  return Term::literal(v, dt);
}
const Cell U = std::nullopt;

ResultTable table(std::vector<std::string> vars, std::vector<ResultRow> rows) {
  return ResultTable{std::move(vars), std::move(rows)};
}

bool same(const ResultTable& e, const ResultTable& a, bool ordered = false,
          std::string* why = nullptr) {
  return equivalent(e, a, ordered, why);
}

TEST(Compare, IdenticalAndEmpty) {
  auto t = table({"x", "y"}, {{I("a"), L("1")}, {U, B("b")}});
  EXPECT_TRUE(same(t, t));
  EXPECT_TRUE(same(t, t, true));
  EXPECT_TRUE(same(table({}, {}), table({}, {})));
  EXPECT_TRUE(same(table({}, {{}}), table({}, {{}})));
  EXPECT_FALSE(same(table({}, {{}}), table({}, {})));
}

TEST(Compare, VariablesAsASet) {
  auto e = table({"x", "y"}, {{I("a"), L("1")}});
  auto a = table({"y", "x"}, {{L("1"), I("a")}});
  EXPECT_TRUE(same(e, a));
  EXPECT_TRUE(same(e, a, true));
  std::string why;
  EXPECT_FALSE(same(e, table({"x", "z"}, {{I("a"), L("1")}}), false, &why));
  EXPECT_NE(why.find("variables differ"), std::string::npos) << why;
  EXPECT_FALSE(same(e, table({"x"}, {{I("a")}}), false, &why));
}

TEST(Compare, BagIgnoresOrderSequenceDoesNot) {
  auto e = table({"x"}, {{L("1")}, {L("2")}, {L("3")}});
  auto a = table({"x"}, {{L("3")}, {L("1")}, {L("2")}});
  EXPECT_TRUE(same(e, a));
  std::string why;
  EXPECT_FALSE(same(e, a, true, &why));
  EXPECT_NE(why.find("solution 1"), std::string::npos) << why;
}

TEST(Compare, DuplicatesCount) {
  auto e = table({"x"}, {{L("a")}, {L("a")}, {L("b")}});
  EXPECT_TRUE(same(e, table({"x"}, {{L("a")}, {L("b")}, {L("a")}})));
  std::string why;
  EXPECT_FALSE(same(e, table({"x"}, {{L("a")}, {L("b")}, {L("b")}}), false, &why));
  EXPECT_NE(why.find("\"a\""), std::string::npos) << why;
  EXPECT_FALSE(same(e, table({"x"}, {{L("a")}, {L("b")}}), false, &why));
  EXPECT_NE(why.find("expected 3 solutions, actual 2"), std::string::npos) << why;
  EXPECT_NE(why.find("missing"), std::string::npos) << why;
  EXPECT_FALSE(same(e, table({"x"}, {{L("a")}, {L("a")}, {L("b")}, {L("c")}}), false, &why));
  EXPECT_NE(why.find("unexpected solution in actual"), std::string::npos) << why;
}

TEST(Compare, UnboundIsNotAValue) {
  EXPECT_FALSE(same(table({"x"}, {{U}}), table({"x"}, {{L("")}})));
  EXPECT_TRUE(same(table({"x", "y"}, {{U, L("1")}}), table({"y", "x"}, {{L("1"), U}})));
}

TEST(Compare, LiteralsAsTerms) {
  EXPECT_FALSE(same(table({"x"}, {{N("01")}}), table({"x"}, {{N("1")}})));
  EXPECT_FALSE(same(table({"x"}, {{N("1")}}), table({"x"}, {{L("1")}})));
  EXPECT_FALSE(same(table({"x"}, {{L("http://ex/a")}}), table({"x"}, {{I("a")}})));
  EXPECT_FALSE(same(table({"x"}, {{B("a")}}), table({"x"}, {{L("a")}})));
  EXPECT_FALSE(same(table({"x"}, {{Term::langLiteral("a", "en")}}), table({"x"}, {{L("a")}})));
  // Simple literals are xsd:string literals.
  EXPECT_TRUE(
      same(table({"x"}, {{L("a")}}), table({"x"}, {{Term::literal("a", vocab::kXsdString)}})));
  // Language tags compare case-insensitively.
  EXPECT_TRUE(same(table({"x"}, {{Term::langLiteral("a", "en-US")}}),
                   table({"x"}, {{Term::langLiteral("a", "en-us")}})));
}

TEST(Compare, NumericByValueOnlyWhenAsked) {
  CompareOptions byValue;
  byValue.numericByValue = true;
  auto check = [&](Cell e, Cell a) {
    return equivalent(table({"x"}, {{e}}), table({"x"}, {{a}}), byValue, nullptr);
  };
  EXPECT_TRUE(check(N("01"), N("1")));
  EXPECT_TRUE(check(N("+0"), N("-0")));
  EXPECT_TRUE(check(N("1.0e6", vocab::kXsdDouble), N("1.0E6", vocab::kXsdDouble)));
  EXPECT_TRUE(check(N("1000000", vocab::kXsdDouble), N("1E6", vocab::kXsdDouble)));
  EXPECT_TRUE(check(N("2.50", vocab::kXsdDecimal), N("2.5", vocab::kXsdDecimal)));
  EXPECT_TRUE(check(N("NaN", vocab::kXsdDouble), N("NaN", vocab::kXsdDouble)));
  const std::string xsdInt = "http://www.w3.org/2001/XMLSchema#int";
  EXPECT_TRUE(check(N("07", xsdInt), N("7", xsdInt)));
  // Derived integer types are other datatypes: RDF term equality, not numeric equality.
  EXPECT_FALSE(check(N("-3", "http://www.w3.org/2001/XMLSchema#negativeInteger"), N("-3")));
  EXPECT_FALSE(check(N("1", xsdInt), N("1")));
  EXPECT_FALSE(check(N("1"), N("1.0", vocab::kXsdDecimal)));  // datatypes still differ
  EXPECT_FALSE(check(N("1", vocab::kXsdDouble), N("1.0000001", vocab::kXsdDouble)));
  EXPECT_FALSE(check(N("x"), N("y")));  // ill-typed: compared as written
  EXPECT_TRUE(check(N("x"), N("x")));
  EXPECT_FALSE(check(L("1"), N("1")));
}

TEST(Compare, BlankNodesByIsomorphism) {
  auto e = table({"x", "y"}, {{B("a"), L("1")}, {B("a"), L("2")}, {B("b"), L("3")}});
  EXPECT_TRUE(same(e, table({"x", "y"}, {{B("q"), L("3")}, {B("p"), L("2")}, {B("p"), L("1")}})));
  // Not a bijection: one expected node split over two actual ones.
  std::string why;
  EXPECT_FALSE(same(e, table({"x", "y"}, {{B("p"), L("1")}, {B("r"), L("2")}, {B("q"), L("3")}}),
                    false, &why));
  EXPECT_FALSE(why.empty());
  // ... or two expected nodes merged into one.
  EXPECT_FALSE(same(e, table({"x", "y"}, {{B("p"), L("1")}, {B("p"), L("2")}, {B("p"), L("3")}})));
  // Blank nodes never equal IRIs or literals.
  EXPECT_FALSE(same(table({"x"}, {{B("a")}}), table({"x"}, {{I("a")}})));
}

TEST(Compare, BlankNodesConsistentAcrossColumns) {
  auto e = table({"x", "y"}, {{B("a"), B("a")}, {B("a"), B("b")}});
  EXPECT_TRUE(same(e, table({"x", "y"}, {{B("m"), B("n")}, {B("m"), B("m")}})));
  EXPECT_FALSE(same(e, table({"x", "y"}, {{B("m"), B("m")}, {B("n"), B("m")}})));
  EXPECT_FALSE(same(e, table({"x", "y"}, {{B("m"), B("m")}, {B("m"), B("m")}})));
}

TEST(Compare, BlankNodesInOrderedResults) {
  auto e = table({"x"}, {{B("a")}, {B("b")}, {B("a")}});
  EXPECT_TRUE(same(e, table({"x"}, {{B("1")}, {B("2")}, {B("1")}}), true));
  std::string why;
  EXPECT_FALSE(same(e, table({"x"}, {{B("1")}, {B("1")}, {B("2")}}), true, &why));
  EXPECT_NE(why.find("solution 2"), std::string::npos) << why;
}

TEST(Compare, DuplicateRowsWithBlankNodes) {
  auto e = table({"x", "y"}, {{B("a"), L("1")}, {B("a"), L("1")}, {B("b"), L("1")}});
  EXPECT_TRUE(same(e, table({"x", "y"}, {{B("q"), L("1")}, {B("p"), L("1")}, {B("q"), L("1")}})));
  EXPECT_FALSE(same(e, table({"x", "y"}, {{B("q"), L("1")}, {B("p"), L("1")}, {B("r"), L("1")}})));
}

/// Rows (x, y) for the edges of a graph over blank nodes, both directions.
ResultTable edges(const std::vector<std::pair<int, int>>& es, const std::string& prefix) {
  ResultTable t{{"x", "y"}, {}};
  for (auto [u, v] : es) {
    t.rows.push_back({B(prefix + std::to_string(u)), B(prefix + std::to_string(v))});
    t.rows.push_back({B(prefix + std::to_string(v)), B(prefix + std::to_string(u))});
  }
  return t;
}

TEST(Compare, RegularStructuresNeedTheSearch) {
  // Two triangles and a hexagon: every node has degree 2, so colour refinement cannot tell
  // them apart; the backtracking search must.
  auto triangles = edges({{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}}, "t");
  auto hexagon = edges({{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 0}}, "h");
  std::string why;
  EXPECT_FALSE(same(triangles, hexagon, false, &why));
  EXPECT_NE(why.find("bijection"), std::string::npos) << why;
  auto hexagon2 = edges({{3, 5}, {5, 1}, {1, 0}, {0, 4}, {4, 2}, {2, 3}}, "z");
  EXPECT_TRUE(same(hexagon, hexagon2, false, &why)) << why;
}

TEST(Compare, LargeRelabelledResultIsFast) {
  std::mt19937 rng(42);
  ResultTable e{{"s", "p", "o"}, {}};
  const int n = 3000;
  for (int i = 0; i < n; ++i)
    e.rows.push_back({B("n" + std::to_string(i)), I("p" + std::to_string(i % 3)),
                      i % 2 ? B("n" + std::to_string((i * 7) % n)) : L(std::to_string(i % 10))});
  ResultTable a = e;
  std::vector<int> perm(n);
  for (int i = 0; i < n; ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), rng);
  for (auto& row : a.rows)
    for (auto& c : row)
      if (c && c->isBlank()) c = B("m" + std::to_string(perm[std::stoi(c->value.substr(1))]));
  std::shuffle(a.rows.begin(), a.rows.end(), rng);
  auto start = std::chrono::steady_clock::now();
  std::string why;
  EXPECT_TRUE(same(e, a, false, &why)) << why;
  // One change breaks it.
  a.rows[17][0] = B("m-new");
  EXPECT_FALSE(same(e, a, false, &why));
  auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                                  start);
  EXPECT_LT(ms.count(), 10000);
}

TEST(Compare, ManyIndistinguishableBlankNodes) {
  // 400 rows that differ only in their blank node: every node has the same colour.
  ResultTable e{{"x", "y"}, {}}, a{{"x", "y"}, {}};
  for (int i = 0; i < 400; ++i) {
    e.rows.push_back({B("e" + std::to_string(i)), L("same")});
    a.rows.push_back({B("a" + std::to_string(399 - i)), L("same")});
  }
  EXPECT_TRUE(same(e, a));
  a.rows.front()[0] = B("a0");  // two rows now share a node
  EXPECT_FALSE(same(e, a));
}

/// Brute force: some bijection of blank labels maps e's rows onto a's as a bag.
bool bruteForce(const ResultTable& e, const ResultTable& a) {
  std::vector<std::string> eb, ab;
  auto collect = [](const ResultTable& t, std::vector<std::string>& out) {
    for (const auto& r : t.rows)
      for (const auto& c : r)
        if (c && c->isBlank() && std::find(out.begin(), out.end(), c->value) == out.end())
          out.push_back(c->value);
  };
  collect(e, eb);
  collect(a, ab);
  if (eb.size() != ab.size() || e.rows.size() != a.rows.size()) return false;
  std::vector<std::size_t> perm(ab.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  auto sorted = [](std::vector<ResultRow> rows) {
    std::sort(rows.begin(), rows.end());
    return rows;
  };
  auto target = sorted(a.rows);
  do {
    std::vector<ResultRow> mapped = e.rows;
    for (auto& r : mapped)
      for (auto& c : r)
        if (c && c->isBlank()) {
          std::size_t i =
              static_cast<std::size_t>(std::find(eb.begin(), eb.end(), c->value) - eb.begin());
          c = Term::blank(ab[perm[i]]);
        }
    if (sorted(mapped) == target) return true;
  } while (std::next_permutation(perm.begin(), perm.end()));
  return false;
}

TEST(Compare, AgreesWithBruteForceOnRandomTables) {
  std::mt19937 rng(7);
  auto randomTable = [&](const std::string& prefix, int rows) {
    ResultTable t{{"x", "y"}, {}};
    std::uniform_int_distribution<int> pick(0, 7);
    for (int r = 0; r < rows; ++r) {
      ResultRow row;
      for (int c = 0; c < 2; ++c) {
        int v = pick(rng);
        if (v < 4)
          row.push_back(B(prefix + std::to_string(v)));
        else if (v < 6)
          row.push_back(L(std::to_string(v)));
        else
          row.push_back(U);
      }
      t.rows.push_back(std::move(row));
    }
    return t;
  };
  int agreeTrue = 0, agreeFalse = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    int rows = 1 + static_cast<int>(rng() % 6);
    ResultTable e = randomTable("e", rows);
    ResultTable a;
    if (iter % 2) {
      // A relabelled, shuffled copy, sometimes with one cell changed.
      a = e;
      std::vector<int> perm = {0, 1, 2, 3};
      std::shuffle(perm.begin(), perm.end(), rng);
      for (auto& r : a.rows)
        for (auto& c : r)
          if (c && c->isBlank()) c = B("a" + std::to_string(perm[c->value[1] - '0']));
      std::shuffle(a.rows.begin(), a.rows.end(), rng);
      if (iter % 3 == 0) a.rows[0][rng() % 2] = B("a" + std::to_string(rng() % 4));
    } else {
      a = randomTable("a", rows);
    }
    bool expected = bruteForce(e, a);
    std::string why;
    ASSERT_EQ(equivalent(e, a, false, &why), expected) << "iteration " << iter << ": " << why;
    (expected ? agreeTrue : agreeFalse)++;
  }
  EXPECT_GT(agreeTrue, 500);
  EXPECT_GT(agreeFalse, 500);
}

TEST(Compare, SearchBudgetIsReported) {
  auto triangles = edges({{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}}, "t");
  auto hexagon = edges({{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 0}}, "h");
  CompareOptions o;
  o.searchBudget = 3;
  std::string why;
  EXPECT_FALSE(equivalent(triangles, hexagon, o, &why));
  EXPECT_NE(why.find("gave up"), std::string::npos) << why;
}

TEST(Compare, CsvProjection) {
  auto actual = table(
      {"s", "o"}, {{I("a"), N("4")}, {I("b"), B("x")}, {I("c"), Term::langLiteral("hi", "en")}});
  auto fromCsv =
      table({"s", "o"},
            {{L("http://ex/a"), L("4")}, {L("http://ex/b"), B("q")}, {L("http://ex/c"), L("hi")}});
  EXPECT_FALSE(same(fromCsv, actual));
  std::string why;
  EXPECT_TRUE(equivalent(fromCsv, actual, compareOptionsFor(Format::Csv, false), &why)) << why;
  EXPECT_EQ(csvProjection(fromCsv), fromCsv);  // idempotent on what a CSV reader gives
  auto wrong = fromCsv;
  wrong.rows[0][1] = L("04");
  EXPECT_FALSE(equivalent(wrong, actual, compareOptionsFor(Format::Csv, false), &why));
}

TEST(Compare, OptionsForFormats) {
  EXPECT_TRUE(compareOptionsFor(Format::Csv, false).csv);
  EXPECT_TRUE(compareOptionsFor(Format::Tsv, false).numericByValue);
  EXPECT_FALSE(compareOptionsFor(Format::Json, false).numericByValue);
  EXPECT_FALSE(compareOptionsFor(Format::Xml, false).csv);
  EXPECT_TRUE(compareOptionsFor(Format::Xml, true).ordered);
}

TEST(Compare, Booleans) {
  QueryResult t, f, tab;
  t.boolean = true;
  f.boolean = false;
  tab.table = table({"x"}, {});
  std::string why;
  CompareOptions o;
  EXPECT_TRUE(equivalent(t, t, o, &why));
  EXPECT_TRUE(why.empty());
  EXPECT_FALSE(equivalent(t, f, o, &why));
  EXPECT_EQ(why, "expected true, actual false");
  EXPECT_FALSE(equivalent(t, tab, o, &why));
  EXPECT_FALSE(equivalent(tab, f, o, &why));
  EXPECT_TRUE(equivalent(tab, tab, o, &why));
}

}  // namespace
}  // namespace rkg::query::results
