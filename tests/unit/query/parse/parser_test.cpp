// SPDX-License-Identifier: MIT
// Query parser tests: AST shapes, literal fidelity, IRI resolution, static rules and errors.
#include <gtest/gtest.h>

#include "query/parse/parser.h"

using namespace rkg::query;
using namespace rkg::query::ast;
using parse::parseQuery;
namespace vocab = rkg::storage::vocab;

namespace {

const std::vector<TriplePattern>& firstTriples(const Query& q) {
  return std::get<TriplesBlock>(q.where.elements.at(0).v).triples;
}

ParseError errorOf(std::string_view text) {
  try {
    parseQuery(text);
  } catch (const ParseError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for: " << text;
  return ParseError("", 0, 0);
}

TEST(Parser, SelectBasics) {
  Query q = parseQuery("select distinct ?s $o WHERE { ?s <http://p> ?o }");
  EXPECT_EQ(q.form, QueryForm::Select);
  EXPECT_TRUE(q.distinct);
  ASSERT_EQ(q.select.size(), 2u);
  EXPECT_EQ(q.select[1].var, "o");
  const auto& t = firstTriples(q);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_TRUE(t[0].s.isVar());
  EXPECT_EQ(t[0].p, Node::iri("http://p"));
}

TEST(Parser, LiteralsKeepLexicalForm) {
  Query q = parseQuery(
      "PREFIX xsd: <http://www.w3.org/2001/XMLSchema#>\n"
      "SELECT * { ?s ?p \"01\"^^xsd:integer, 007, +1.50, -2E0, true, 'x'@en-GB, \"y\" }");
  const auto& t = firstTriples(q);
  ASSERT_EQ(t.size(), 7u);
  EXPECT_EQ(t[0].o, Node::literal("01", std::string(vocab::kXsdInteger)));
  EXPECT_EQ(t[1].o, Node::literal("007", std::string(vocab::kXsdInteger)));
  EXPECT_EQ(t[2].o, Node::literal("+1.50", std::string(vocab::kXsdDecimal)));
  EXPECT_EQ(t[3].o, Node::literal("-2E0", std::string(vocab::kXsdDouble)));
  EXPECT_EQ(t[4].o, Node::literal("true", std::string(vocab::kXsdBoolean)));
  EXPECT_EQ(t[5].o, Node::literal("x", std::string(vocab::kRdfLangString), "en-GB"));
  EXPECT_EQ(t[6].o, Node::literal("y", std::string(vocab::kXsdString)));
}

TEST(Parser, BaseAndPrefixResolution) {
  Query q = parseQuery(
      "BASE <http://example.org/a/b>\n"
      "PREFIX : <c/>\n"
      "PREFIX ex: <http://other/>\n"
      "SELECT * { <d> :e <../f>, ex:g\\.h, ex:x%3Ay, <#frag> }");
  const auto& t = firstTriples(q);
  EXPECT_EQ(t[0].s.value, "http://example.org/a/d");
  EXPECT_EQ(t[0].p.value, "http://example.org/a/c/e");
  EXPECT_EQ(t[0].o.value, "http://example.org/f");
  EXPECT_EQ(t[1].o.value, "http://other/g.h");
  EXPECT_EQ(t[2].o.value, "http://other/x%3Ay");
  EXPECT_EQ(t[3].o.value, "http://example.org/a/b#frag");
  EXPECT_EQ(q.baseIri, "http://example.org/a/b");
}

TEST(Parser, OptionsBaseAndPredefinedPrefixes) {
  parse::Options o;
  o.baseIri = "file:///tmp/q.rq";
  o.prefixes = {{"kgs", "http://kgs/"}};
  Query q = parseQuery("SELECT * { <data.ttl> kgs:p ?o }", o);
  EXPECT_EQ(firstTriples(q)[0].s.value, "file:///tmp/data.ttl");
  EXPECT_EQ(firstTriples(q)[0].p.value, "http://kgs/p");
}

TEST(Parser, RelativeIrisStayAsWrittenWithoutAbsoluteBase) {
  Query q = parseQuery("SELECT * { <a/../b> <p> ?o }");
  EXPECT_EQ(firstTriples(q)[0].s.value, "a/../b");
  Query r = parseQuery("BASE <rel/> SELECT * { <x> <p> ?o }");
  EXPECT_EQ(firstTriples(r)[0].s.value, "x");
  Query t = parseQuery("BASE <http://h/a/> BASE <b/> SELECT * { <x> <p> ?o }");
  EXPECT_EQ(firstTriples(t)[0].s.value, "http://h/a/b/x");
}

TEST(Parser, UndefinedPrefixIsAnError) {
  ParseError e = errorOf("SELECT * {\n  ?s nope:p ?o }");
  EXPECT_EQ(e.line, 2u);
  EXPECT_EQ(e.column, 6u);
  EXPECT_NE(e.detail.find("nope"), std::string::npos);
}

TEST(Parser, ErrorsNameLineColumnAndExpectation) {
  ParseError e = errorOf("SELECT ?x\nWHERE {\n  ?x ?p }");
  EXPECT_EQ(e.line, 3u);
  EXPECT_EQ(e.column, 9u);
  EXPECT_NE(e.detail.find("expected"), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("line 3, column 9"), std::string::npos);
  ParseError f = errorOf("SELECT ?x { ?x ?p ?o } LIMIT -1");
  EXPECT_NE(f.detail.find("non-negative integer"), std::string::npos);
  ParseError g = errorOf("SELEC * {}");
  EXPECT_NE(g.detail.find("SELECT, CONSTRUCT, DESCRIBE or ASK"), std::string::npos);
}

TEST(Parser, KeywordsAreCaseInsensitiveButANot) {
  EXPECT_NO_THROW(parseQuery("sElEcT * wHeRe { ?s a ?o } oRdEr By ?s"));
  EXPECT_THROW(parseQuery("SELECT * { ?s A ?o }"), ParseError);
}

TEST(Parser, PropertyListsObjectListsAndBlankNodes) {
  Query q = parseQuery("SELECT * { ?s <p> ?a, ?b ; <q> [ <r> 1 ] ; ; . [] <t> _:x }");
  const auto& t = firstTriples(q);
  ASSERT_EQ(t.size(), 5u);
  EXPECT_EQ(t[0].o.value, "a");
  EXPECT_EQ(t[1].o.value, "b");
  // the nested triple comes first, then the one using the fresh blank node
  EXPECT_TRUE(t[2].s.isBlank());
  EXPECT_EQ(t[2].p.value, "r");
  EXPECT_EQ(t[3].o, t[2].s);
  EXPECT_TRUE(t[4].s.isBlank());
  EXPECT_NE(t[4].s, t[2].s);
  EXPECT_EQ(t[4].o, Node::blank("x"));
}

TEST(Parser, CollectionsBecomeRdfLists) {
  Query q = parseQuery("SELECT * { ?s <p> (1 ?x) . () <q> ?y }");
  const auto& t = firstTriples(q);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_EQ(t[0].p.value, std::string(vocab::kRdf) + "first");
  EXPECT_EQ(t[1].p.value, std::string(vocab::kRdf) + "rest");
  EXPECT_EQ(t[3].o.value, std::string(vocab::kRdf) + "nil");
  EXPECT_EQ(t[4].o, t[0].s);
  EXPECT_EQ(t[5].s.value, std::string(vocab::kRdf) + "nil");
}

TEST(Parser, PropertyPaths) {
  Query q =
      parseQuery("SELECT * { ?s <a>/^<b>|<c>+ ?o . ?s !(<d>|^a) ?o . ?s (<e>)? ?o . ?s <f> ?o }");
  const auto& t = firstTriples(q);
  ASSERT_EQ(t.size(), 4u);
  ASSERT_TRUE(t[0].path);
  const Path& alt = *t[0].path;
  EXPECT_EQ(alt.kind, Path::Kind::Alternative);
  ASSERT_EQ(alt.children.size(), 2u);
  EXPECT_EQ(alt.children[0].kind, Path::Kind::Sequence);
  EXPECT_EQ(alt.children[0].children[1].kind, Path::Kind::Inverse);
  EXPECT_EQ(alt.children[1].kind, Path::Kind::OneOrMore);
  ASSERT_TRUE(t[1].path);
  EXPECT_EQ(t[1].path->kind, Path::Kind::NegatedSet);
  ASSERT_EQ(t[1].path->children.size(), 2u);
  EXPECT_EQ(t[1].path->children[1].kind, Path::Kind::Inverse);
  EXPECT_EQ(t[1].path->children[1].children[0].iri, std::string(vocab::kRdfType));
  ASSERT_TRUE(t[2].path);
  EXPECT_EQ(t[2].path->kind, Path::Kind::ZeroOrOne);
  EXPECT_FALSE(t[3].path);  // a plain IRI is an ordinary predicate
  EXPECT_THROW(parseQuery("CONSTRUCT { ?s <a>/<b> ?o } WHERE {}"), ParseError);
}

TEST(Parser, GraphPatternElements) {
  Query q = parseQuery(
      "SELECT * { ?s ?p ?o OPTIONAL { ?o ?q ?r } MINUS { ?s ?x ?y } { ?a ?b ?c } UNION { ?d ?e ?f }"
      " GRAPH <g> { ?g ?h ?i } SERVICE SILENT ?ep { ?j ?k ?l } FILTER(?o) BIND(1 AS ?z)"
      " VALUES ?v { 1 UNDEF } }");
  const auto& e = q.where.elements;
  ASSERT_EQ(e.size(), 9u);
  EXPECT_TRUE(std::holds_alternative<TriplesBlock>(e[0].v));
  EXPECT_TRUE(std::holds_alternative<OptionalElement>(e[1].v));
  EXPECT_TRUE(std::holds_alternative<MinusElement>(e[2].v));
  EXPECT_EQ(std::get<UnionElement>(e[3].v).branches.size(), 2u);
  EXPECT_EQ(std::get<GraphElement>(e[4].v).name, Node::iri("g"));
  EXPECT_TRUE(std::get<ServiceElement>(e[5].v).silent);
  EXPECT_TRUE(std::holds_alternative<FilterElement>(e[6].v));
  EXPECT_EQ(std::get<BindElement>(e[7].v).var, "z");
  const auto& v = std::get<ValuesElement>(e[8].v).values;
  ASSERT_EQ(v.rows.size(), 2u);
  EXPECT_FALSE(v.rows[1][0].has_value());
}

TEST(Parser, ExpressionsPrecedenceAndSignedLiterals) {
  Query q = parseQuery("SELECT * { FILTER(1 + 2 * 3 = 7 || ?x -1 > 0 && !?b) }");
  const Expr& e = std::get<FilterElement>(q.where.elements[0].v).expr;
  ASSERT_EQ(e.kind, ExprKind::Or);
  const Expr& eq = e.args[0];
  ASSERT_EQ(eq.kind, ExprKind::Equal);
  ASSERT_EQ(eq.args[0].kind, ExprKind::Add);
  EXPECT_EQ(eq.args[0].args[1].kind, ExprKind::Multiply);
  const Expr& conj = e.args[1];
  ASSERT_EQ(conj.kind, ExprKind::And);
  const Expr& sub = conj.args[0].args[0];
  ASSERT_EQ(sub.kind, ExprKind::Subtract);
  EXPECT_EQ(sub.args[1].node.value, "1");  // the sign became the operator
  EXPECT_EQ(conj.args[1].kind, ExprKind::Not);
}

TEST(Parser, BuiltInsAndFunctions) {
  Query q = parseQuery(
      "PREFIX xsd: <http://www.w3.org/2001/XMLSchema#>\n"
      "SELECT * { FILTER(strlen(?x)) FILTER(xsd:integer(?y)) FILTER(REGEX(?x, 'a', 'i'))"
      " FILTER(?x NOT IN (1, 2)) FILTER(NOT EXISTS { ?a ?b ?c }) FILTER(BNODE()) }");
  auto expr = [&](std::size_t i) -> const Expr& {
    return std::get<FilterElement>(q.where.elements[i].v).expr;
  };
  EXPECT_EQ(expr(0).kind, ExprKind::Builtin);
  EXPECT_EQ(expr(0).name, "STRLEN");
  EXPECT_EQ(expr(1).kind, ExprKind::Function);
  EXPECT_EQ(expr(1).name, "http://www.w3.org/2001/XMLSchema#integer");
  EXPECT_EQ(expr(2).args.size(), 3u);
  EXPECT_EQ(expr(3).kind, ExprKind::NotIn);
  EXPECT_EQ(expr(3).args.size(), 3u);
  EXPECT_EQ(expr(4).kind, ExprKind::NotExists);
  ASSERT_TRUE(expr(4).pattern);
  EXPECT_EQ(expr(4).pattern->elements.size(), 1u);
  EXPECT_TRUE(expr(5).args.empty());
  EXPECT_THROW(parseQuery("SELECT * { FILTER(STRLEN(?x, ?y)) }"), ParseError);
  EXPECT_THROW(parseQuery("SELECT * { FILTER(NOW(1)) }"), ParseError);
  EXPECT_THROW(parseQuery("SELECT * { FILTER(NOSUCHFN(1)) }"), ParseError);
  EXPECT_THROW(parseQuery("SELECT * { FILTER(BOUND(1)) }"), ParseError);
}

TEST(Parser, AggregatesAndSolutionModifiers) {
  Query q = parseQuery(
      "SELECT ?g (COUNT(*) AS ?n) (COUNT(DISTINCT ?x) AS ?d) (GROUP_CONCAT(?x ; separator='|') AS "
      "?c)"
      " { ?g ?p ?x } GROUP BY ?g (STR(?x)) (?p AS ?q) HAVING (SUM(?x) > 1) ORDER BY DESC(?n) "
      "ASC(?g) ?d"
      " OFFSET 5 LIMIT 10");
  ASSERT_EQ(q.select.size(), 4u);
  const Expr& count = *q.select[1].expr;
  EXPECT_EQ(count.kind, ExprKind::Aggregate);
  EXPECT_EQ(count.name, "COUNT");
  EXPECT_TRUE(count.star);
  EXPECT_TRUE(q.select[2].expr->distinct);
  EXPECT_TRUE(q.select[3].expr->hasSeparator);
  EXPECT_EQ(q.select[3].expr->separator, "|");
  ASSERT_EQ(q.groupBy.size(), 3u);
  EXPECT_EQ(q.groupBy[2].var, "q");
  ASSERT_EQ(q.orderBy.size(), 3u);
  EXPECT_TRUE(q.orderBy[0].descending);
  EXPECT_FALSE(q.orderBy[1].descending);
  EXPECT_EQ(q.limit, 10u);
  EXPECT_EQ(q.offset, 5u);
  EXPECT_THROW(parseQuery("SELECT * { FILTER(COUNT(?x) > 1) }"), ParseError);
  EXPECT_THROW(parseQuery("SELECT (SUM(COUNT(?x)) AS ?s) {}"), ParseError);
  EXPECT_THROW(parseQuery("SELECT * {} GROUP BY (COUNT(?x))"), ParseError);
}

TEST(Parser, OtherQueryForms) {
  Query c = parseQuery("CONSTRUCT { ?s <p> ?o } FROM <g1> FROM NAMED <g2> WHERE { ?s ?q ?o }");
  EXPECT_EQ(c.form, QueryForm::Construct);
  EXPECT_EQ(c.constructTemplate.size(), 1u);
  EXPECT_EQ(c.from, std::vector<std::string>{"g1"});
  EXPECT_EQ(c.fromNamed, std::vector<std::string>{"g2"});
  Query cw = parseQuery("CONSTRUCT WHERE { ?s ?p ?o }");
  EXPECT_TRUE(cw.constructWhere);
  EXPECT_EQ(cw.constructTemplate.size(), 1u);
  Query d = parseQuery("DESCRIBE <x> ?y");
  EXPECT_EQ(d.form, QueryForm::Describe);
  EXPECT_FALSE(d.hasWhere);
  EXPECT_EQ(d.describe.size(), 2u);
  Query a = parseQuery("ASK { ?s ?p ?o }");
  EXPECT_EQ(a.form, QueryForm::Ask);
  Query v = parseQuery("SELECT * {} VALUES (?a ?b) { (1 2) (UNDEF <x>) }");
  ASSERT_TRUE(v.values);
  EXPECT_EQ(v.values->rows.size(), 2u);
}

TEST(Parser, SubSelect) {
  Query q = parseQuery("SELECT ?x { { SELECT ?x { ?x ?p ?o } LIMIT 1 } }");
  const auto& u = std::get<UnionElement>(q.where.elements[0].v);
  const auto& sub = std::get<SubSelectElement>(u.branches[0].elements[0].v);
  EXPECT_EQ(sub.query->limit, 1u);
  // a sub-select must be alone in its group
  EXPECT_THROW(parseQuery("SELECT * { ?s ?p ?o SELECT * {} }"), ParseError);
}

TEST(Parser, StaticRulesOfSelect) {
  EXPECT_THROW(parseQuery("SELECT (1 AS ?x) { ?x ?p ?o }"), ParseError);
  EXPECT_THROW(parseQuery("SELECT ?x (1 AS ?x) {}"), ParseError);
  EXPECT_THROW(parseQuery("SELECT * { ?s ?p ?o } GROUP BY ?s"), ParseError);
  EXPECT_THROW(parseQuery("SELECT ?o { ?s ?p ?o } GROUP BY ?s"), ParseError);
  EXPECT_THROW(parseQuery("SELECT ?o (COUNT(?s) AS ?c) { ?s ?p ?o }"), ParseError);
  EXPECT_NO_THROW(
      parseQuery("SELECT ?k (COUNT(?s) AS ?c) ((?c + 1) AS ?d) { ?s ?p ?o } "
                 "GROUP BY (STR(?o) AS ?k)"));
  EXPECT_NO_THROW(parseQuery("SELECT (COUNT(?s) AS ?c) { ?s ?p ?o }"));
}

TEST(Parser, StaticErrorsPointAtTheVariable) {
  ParseError e = errorOf("SELECT ?s\n  ?o { ?s ?p ?o } GROUP BY ?s");
  EXPECT_EQ(e.line, 2u);
  EXPECT_EQ(e.column, 3u);
  EXPECT_NE(e.detail.find("?o"), std::string::npos);
  ParseError f = errorOf("SELECT (1 AS ?o) { ?s ?p ?o }");
  EXPECT_EQ(f.line, 1u);
  EXPECT_EQ(f.column, 14u);
}

TEST(Parser, BindScope) {
  EXPECT_THROW(parseQuery("SELECT * { ?s ?p ?o BIND(1 AS ?o) }"), ParseError);
  EXPECT_THROW(parseQuery("SELECT * { { ?s ?p ?o } BIND(1 AS ?o) }"), ParseError);
  EXPECT_NO_THROW(parseQuery("SELECT * { ?s ?p ?o { BIND(1 AS ?o) } }"));
  EXPECT_NO_THROW(parseQuery("SELECT * { BIND(1 AS ?o) ?s ?p ?o }"));
  EXPECT_NO_THROW(parseQuery("SELECT * { ?s ?p ?o MINUS { ?s ?p ?x } BIND(1 AS ?x) }"));
}

TEST(Parser, BlankNodeLabelsAreScopedToOneBgp) {
  EXPECT_NO_THROW(parseQuery("SELECT * { _:a ?p ?o . FILTER(?o) _:a ?q ?r }"));
  EXPECT_THROW(parseQuery("SELECT * { _:a ?p ?o OPTIONAL { _:a ?q ?r } }"), ParseError);
  EXPECT_THROW(parseQuery("SELECT * { { _:a ?p ?o } { _:a ?q ?r } }"), ParseError);
}

TEST(Parser, ValuesRowsMustMatchVariables) {
  EXPECT_THROW(parseQuery("SELECT * { VALUES (?a ?b) { (1) } }"), ParseError);
  EXPECT_THROW(parseQuery("SELECT * { VALUES (?a) { (1 2) } }"), ParseError);
  EXPECT_THROW(parseQuery("SELECT * { VALUES ?a { ?b } }"), ParseError);
  EXPECT_NO_THROW(parseQuery("SELECT * { VALUES () { () () } }"));
}

TEST(Parser, HostileInputFailsCleanly) {
  std::string deep(100000, '(');
  EXPECT_THROW(parseQuery("SELECT * { FILTER" + deep + " }"), LimitExceeded);
  std::string groups(100000, '{');
  EXPECT_THROW(parseQuery("SELECT * " + groups), LimitExceeded);
  std::string sum = "1";
  for (int i = 0; i < 100000; ++i) sum += "+1";
  EXPECT_THROW(parseQuery("SELECT * { FILTER(" + sum + ") }"), LimitExceeded);
  std::string unions = "{}";
  for (int i = 0; i < 100000; ++i) unions += " UNION {}";
  EXPECT_THROW(parseQuery("SELECT * { " + unions + " }"), LimitExceeded);
  // The limit counts nesting and chains alike, and can be set.
  parse::Options o;
  o.maxDepth = 3;
  EXPECT_NO_THROW(parseQuery("SELECT * { FILTER(1+1) }", o));
  EXPECT_THROW(parseQuery("SELECT * { FILTER(1+1+1+1) }", o), LimitExceeded);
  try {
    parseQuery("SELECT * {\n {{{ }}} }", o);
    FAIL();
  } catch (const LimitExceeded& e) {
    EXPECT_EQ(std::string(e.what()),
              "line 2, column 3: the query's nesting depth exceeds the limit max-query-depth = 3");
  }
  EXPECT_THROW(parseQuery(std::string("SELECT * { ?s ?p \"\xff\" }")), ParseError);
  EXPECT_THROW(parseQuery(""), ParseError);
}

}  // namespace
