// SPDX-License-Identifier: MIT
// The optimizer passes, each on its own and through optimize() with switches and timings.
#include <gtest/gtest.h>

#include "query/algebra/algebra.h"
#include "query/opt/optimizer.h"
#include "query/parse/parser.h"

namespace rkg::query::opt {
namespace {

algebra::Op whereOf(std::string_view sparql) {
  return algebra::translate(
             parse::parseQuery(std::string("PREFIX : <http://ex/>\n") + std::string(sparql)))
      .op;
}

/// Predicate-driven estimates: :rare is cheap, :common expensive, bound variables divide.
class FakeEstimator : public Estimator {
 public:
  double triple(const algebra::Triple& t, const std::set<std::string>& bound) const override {
    double c = t.p.value == "http://ex/rare" ? 2 : t.p.value == "http://ex/common" ? 10000 : 100;
    for (const Node* n : {&t.s, &t.o})
      if (n->isVar() && bound.count(n->value)) c /= 50;
    return c;
  }
};

TEST(OptimizerPasses, MergesJoinedBgps) {
  algebra::Bgp a, b;
  a.triples.push_back({Node::var("s"), Node::iri("http://ex/p"), Node::var("o")});
  b.triples.push_back({Node::var("o"), Node::iri("http://ex/q"), Node::var("x")});
  algebra::Op j{algebra::Join{algebra::Op{a}, algebra::Op{b}}};
  algebra::Op out = optimize(j, Options{true, false, false, false, false}, nullptr);
  ASSERT_TRUE(out.is<algebra::Bgp>());
  EXPECT_EQ(out.as<algebra::Bgp>().triples.size(), 2u);
}

TEST(OptimizerPasses, PushesFiltersIntoTheLeftOfOptional) {
  algebra::Op op = whereOf("SELECT * { ?s :p ?o OPTIONAL { ?s :q ?x } FILTER(?o > 1) }");
  std::string before = algebra::toSse(op);
  EXPECT_LT(before.find("(filter"), before.find("(leftjoin")) << before;
  std::string after = algebra::toSse(optimize(op, Options{}, nullptr));
  // The filter now sits between the left join and its left BGP.
  EXPECT_LT(after.find("(leftjoin"), after.find("(filter")) << after;
  // A filter on the optional side's variable must stay above the left join.
  std::string kept = algebra::toSse(
      optimize(whereOf("SELECT * { ?s :p ?o OPTIONAL { ?s :q ?x } FILTER(!bound(?x)) }"), Options{},
               nullptr));
  EXPECT_LT(kept.find("(filter"), kept.find("(leftjoin")) << kept;
}

TEST(OptimizerPasses, FoldsConstantExpressions) {
  std::string out = algebra::toSse(optimize(
      whereOf("SELECT * { ?s :p ?o FILTER(1 + 1 = 2) BIND(2 * 3 AS ?six) }"), Options{}, nullptr));
  EXPECT_EQ(out.find("(filter"), std::string::npos) << out;
  EXPECT_NE(out.find("?six 6"), std::string::npos) << out;
}

TEST(OptimizerPasses, OrdersTriplesBySelectivity) {
  FakeEstimator est;
  algebra::Op op = whereOf("SELECT * { ?a :common ?b . ?b :other ?c . ?c :rare ?d }");
  algebra::Op out = optimize(op, Options{}, &est);
  std::string sse = algebra::toSse(out);
  EXPECT_LT(sse.find("rare"), sse.find("other")) << sse;
  EXPECT_LT(sse.find("other"), sse.find("common")) << sse;
}

TEST(OptimizerPasses, PushesLimitsIntoUnionBranches) {
  std::string out = algebra::toSse(
      optimize(whereOf("SELECT * { { ?s :p ?o } UNION { ?s :q ?o } } LIMIT 5 OFFSET 2"), Options{},
               nullptr));
  std::size_t first = out.find("(slice _ 7");
  ASSERT_NE(first, std::string::npos) << out;
  EXPECT_NE(out.find("(slice _ 7", first + 1), std::string::npos) << out;
}

TEST(OptimizerPasses, PassesAreSwitchableAndTimed) {
  algebra::Op op = whereOf("SELECT * { ?s :p ?o OPTIONAL { ?s :q ?x } FILTER(?o > 1) }");
  std::vector<PassTiming> timings;
  Options off;
  off.pushFilters = false;
  std::string out = algebra::toSse(optimize(op, off, nullptr, &timings));
  EXPECT_LT(out.find("(filter"), out.find("(leftjoin")) << out;
  ASSERT_FALSE(timings.empty());
  for (const auto& t : timings) {
    EXPECT_NE(t.pass, "push-filters");
    EXPECT_NE(t.pass, "order-joins");  // no estimator
    EXPECT_GE(t.micros, 0);
  }
}

TEST(OptimizerPasses, CertainVariables) {
  auto vars = certainVariables(whereOf("SELECT * { ?s :p ?o OPTIONAL { ?s :q ?x } }"));
  EXPECT_TRUE(vars.count("s"));
  EXPECT_TRUE(vars.count("o"));
  EXPECT_FALSE(vars.count("x"));
}

}  // namespace
}  // namespace rkg::query::opt
