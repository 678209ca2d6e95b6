// SPDX-License-Identifier: MIT
// Unit tests of the algebra's simplifying constructors, scoping and term printing.
#include <gtest/gtest.h>

#include "query/algebra/algebra.h"
#include "query/parse/parser.h"

using namespace rkg::query;
using namespace rkg::query::algebra;
namespace vocab = rkg::storage::vocab;

namespace {

Op bgp(std::vector<Triple> ts) { return Op{Bgp{std::move(ts)}}; }
Triple spo(const char* s, const char* p, const char* o) {
  return Triple{Node::var(s), Node::iri(p), Node::var(o)};
}

TEST(Constructors, JoinWithEmptyBgpFoldsAway) {
  Op path{PathPattern{Node::var("a"), Path::link("http://p"), Node::var("b")}};
  Op j = join(emptyBgp(), path);
  ASSERT_TRUE(j.is<PathPattern>());
  Op k = join(path, emptyBgp());
  ASSERT_TRUE(k.is<PathPattern>());
  EXPECT_TRUE(isEmptyBgp(join(emptyBgp(), emptyBgp())));
}

TEST(Constructors, JoinOfTwoBgpsMerges) {
  Op j = join(bgp({spo("a", "http://p", "b")}), bgp({spo("b", "http://q", "c")}));
  ASSERT_TRUE(j.is<Bgp>());
  ASSERT_EQ(j.as<Bgp>().triples.size(), 2u);
  EXPECT_EQ(j.as<Bgp>().triples[1].p.value, "http://q");
}

TEST(Constructors, JoinOfOtherOperatorsNests) {
  Op g{Graph{Node::var("g"), Box<Op>(bgp({spo("a", "http://p", "b")}))}};
  Op j = join(bgp({spo("a", "http://p", "b")}), g);
  ASSERT_TRUE(j.is<Join>());
  EXPECT_TRUE(j.as<Join>().left->is<Bgp>());
  EXPECT_TRUE(j.as<Join>().right->is<Graph>());
}

TEST(Constructors, FilterMergesAndDropsEmpty) {
  Op input = bgp({spo("a", "http://p", "b")});
  EXPECT_TRUE(filter({}, input).is<Bgp>());
  Op f = filter({Expr::variable("a")}, input);
  Op ff = filter({Expr::variable("b")}, f);
  ASSERT_TRUE(ff.is<Filter>());
  EXPECT_EQ(ff.as<Filter>().exprs.size(), 2u);
  EXPECT_TRUE(ff.as<Filter>().input->is<Bgp>());
}

TEST(Values, OpsAreDeepCopies) {
  Op a = join(bgp({spo("a", "http://p", "b")}),
              Op{Graph{Node::var("g"), Box<Op>(bgp({spo("a", "http://q", "b")}))}});
  Op b = a;
  b.as<Join>().right->as<Graph>().name = Node::iri("http://changed");
  EXPECT_EQ(a.as<Join>().right->as<Graph>().name.value, "g");
  EXPECT_NE(toSse(a), toSse(b));
}

TEST(Scope, InScopeVariablesFollowSpecTable) {
  auto q = parse::parseQuery(
      "SELECT * { ?a <p> ?b OPTIONAL { ?b <q> ?c } MINUS { ?d <r> ?e } BIND(1 AS ?f) "
      "GRAPH ?g { ?h <s> _:x } }");
  Query t = translate(q);
  std::vector<std::string> expected{"a", "b", "c", "f", "g", "h"};
  ASSERT_TRUE(t.op.is<Project>());
  EXPECT_EQ(t.op.as<Project>().vars, expected);
  // the blank node is an internal variable: in scope, but not projected by SELECT *
  auto all = inScopeVariables(*t.op.as<Project>().input);
  EXPECT_NE(std::find(all.begin(), all.end(), "?x"), all.end());
}

TEST(Printing, TermsKeepTheirLexicalForm) {
  EXPECT_EQ(toSse(Node::literal("01", std::string(vocab::kXsdInteger))), "01");
  EXPECT_EQ(toSse(Node::literal("-1.50", std::string(vocab::kXsdDecimal))), "-1.50");
  EXPECT_EQ(toSse(Node::literal("1e3", std::string(vocab::kXsdDouble))), "1e3");
  // not in Turtle's short form: the full typed literal
  EXPECT_EQ(toSse(Node::literal(" 1", std::string(vocab::kXsdInteger))),
            "\" 1\"^^<http://www.w3.org/2001/XMLSchema#integer>");
  EXPECT_EQ(toSse(Node::literal("TRUE", std::string(vocab::kXsdBoolean))),
            "\"TRUE\"^^<http://www.w3.org/2001/XMLSchema#boolean>");
  EXPECT_EQ(toSse(Node::literal("a\"b", std::string(vocab::kXsdString))), "\"a\\\"b\"");
  EXPECT_EQ(toSse(Node::literal("chat", std::string(vocab::kRdfLangString), "fr")), "\"chat\"@fr");
  EXPECT_EQ(toSse(Node::var("x")), "?x");
  EXPECT_EQ(toSse(Node::iri("http://a/b")), "<http://a/b>");
}

TEST(Translate, GroupGraphPatternAlone) {
  auto q = parse::parseQuery("SELECT * { ?s ?p ?o OPTIONAL { ?o ?q ?r FILTER(?r) } }");
  Op op = translate(q.where);
  ASSERT_TRUE(op.is<LeftJoin>());
  EXPECT_EQ(op.as<LeftJoin>().filter.size(), 1u);
  EXPECT_TRUE(op.as<LeftJoin>().right->is<Bgp>());
}

TEST(Translate, DeleteWhereBecomesModify) {
  auto u = parse::parseUpdate("DELETE WHERE { ?s <p> ?o }");
  Update t = translate(u);
  ASSERT_EQ(t.operations.size(), 1u);
  const auto* m = std::get_if<Modify>(&t.operations[0].v);
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->deleteTemplate.size(), 1u);
  EXPECT_TRUE(m->insertTemplate.empty());
  ASSERT_TRUE(m->where.is<Bgp>());
  EXPECT_EQ(m->where.as<Bgp>().triples.size(), 1u);
}

TEST(Translate, DescribeStarListsProjectedVariables) {
  Query t = translate(parse::parseQuery("DESCRIBE * { ?x <p> ?y }"));
  ASSERT_EQ(t.describe.size(), 2u);
  EXPECT_EQ(t.describe[0], Node::var("x"));
  EXPECT_EQ(t.describe[1], Node::var("y"));
}

}  // namespace
