// SPDX-License-Identifier: MIT
// Semantics of the evaluation operators, end to end through the engine on small stores.
#include <gtest/gtest.h>

#include <set>

#include "query/eval/context.h"
#include "tests/unit/query/eval/eval_fixture.h"

namespace rkg::query::testing {
namespace {

constexpr std::string_view kPrefix = "PREFIX : <http://ex/>\n";

std::string q(std::string_view body) { return std::string(kPrefix) + std::string(body); }

class OperatorsTest : public EngineFixture {};

TEST_F(OperatorsTest, BgpJoinsOnSharedVariables) {
  load(R"(@prefix : <http://ex/> .
    :a :knows :b . :b :knows :c . :c :name "C" . :b :name "B" .)");
  expectRows(q("SELECT ?x ?n WHERE { ?x :knows ?y . ?y :name ?n }"),
             "?x\t?n\n<http://ex/a>\t\"B\"\n<http://ex/b>\t\"C\"\n");
  expectRows(q("SELECT ?x WHERE { ?x :knows ?x }"), "?x\n");
}

TEST_F(OperatorsTest, OptionalFilterSeesBothSidesButNestedGroupFilterDoesNot) {
  load(R"(@prefix : <http://ex/> .
    :a :v 1 . :b :v 2 . :a :w 10 . :b :w 20 .)");
  // The OPTIONAL's own FILTER is the left join condition: it sees ?v from the left.
  expectRows(q("SELECT ?x ?w WHERE { ?x :v ?v OPTIONAL { ?x :w ?w FILTER(?v = 2) } }"),
             "?x\t?w\n<http://ex/a>\t\n<http://ex/b>\t20\n");
  // A FILTER in a nested group is evaluated on that group alone: ?v is unbound there.
  expectRows(q("SELECT ?x ?w WHERE { ?x :v ?v OPTIONAL { { ?x :w ?w FILTER(?v = 2) } } }"),
             "?x\t?w\n<http://ex/a>\t\n<http://ex/b>\t\n");
}

TEST_F(OperatorsTest, OptionalKeepsUnmatchedRowsAndChains) {
  load(R"(@prefix : <http://ex/> .
    :a :p 1 . :b :p 2 . :a :q "x" . :b :r "y" .)");
  expectRows(q("SELECT ?s ?q ?r WHERE { ?s :p ?o OPTIONAL { ?s :q ?q } OPTIONAL { ?s :r ?r } }"),
             "?s\t?q\t?r\n<http://ex/a>\t\"x\"\t\n<http://ex/b>\t\t\"y\"\n");
}

TEST_F(OperatorsTest, MinusWithDisjointDomainsRemovesNothing) {
  load(R"(@prefix : <http://ex/> .
    :a :p 1 . :b :p 2 . :c :q 3 .)");
  expectRows(q("SELECT ?x WHERE { ?x :p ?v MINUS { ?y :q ?z } }"),
             "?x\n<http://ex/a>\n<http://ex/b>\n");
  expectRows(q("SELECT ?x WHERE { ?x :p ?v MINUS { ?x :p 2 } }"), "?x\n<http://ex/a>\n");
}

TEST_F(OperatorsTest, UnionConcatenatesBranches) {
  load(R"(@prefix : <http://ex/> .
    :a :p 1 . :b :q 2 .)");
  expectRows(q("SELECT ?x ?v ?w WHERE { { ?x :p ?v } UNION { ?x :q ?w } }"),
             "?x\t?v\t?w\n<http://ex/a>\t1\t\n<http://ex/b>\t\t2\n");
}

TEST_F(OperatorsTest, PathClosuresTerminateOnCycles) {
  load(R"(@prefix : <http://ex/> .
    :a :p :b . :b :p :c . :c :p :a . :c :r :d .)");
  expectRows(q("SELECT ?x WHERE { :a :p* ?x }"),
             "?x\n<http://ex/a>\n<http://ex/b>\n<http://ex/c>\n");
  expectRows(q("SELECT ?x WHERE { :a :p+ ?x }"),
             "?x\n<http://ex/a>\n<http://ex/b>\n<http://ex/c>\n");
  expectRows(q("SELECT ?x WHERE { :a :p? ?x }"), "?x\n<http://ex/a>\n<http://ex/b>\n");
  expectRows(q("SELECT ?x WHERE { ?x :p+ :a }"),
             "?x\n<http://ex/a>\n<http://ex/b>\n<http://ex/c>\n");
  expectRows(q("SELECT ?x WHERE { :a (:p/:p)/:r ?x }"), "?x\n<http://ex/d>\n");
  expectRows(q("SELECT ?x WHERE { :b ^:p ?x }"), "?x\n<http://ex/a>\n");
  expectRows(q("SELECT ?x WHERE { :c !(:p) ?x }"), "?x\n<http://ex/d>\n");
  expectRows(q("SELECT ?x WHERE { :c (:p|:r) ?x }"), "?x\n<http://ex/a>\n<http://ex/d>\n");
}

TEST_F(OperatorsTest, ZeroLengthPathIncludesConstantsNotInTheGraph) {
  load(R"(@prefix : <http://ex/> .
    :a :p :b .)");
  expectRows(q("SELECT ?x WHERE { :zzz :p* ?x }"), "?x\n<http://ex/zzz>\n");
  // Both ends variables: only nodes of the graph, whatever flows in.
  expectRows(q("SELECT ?v WHERE { VALUES ?v { :zzz :a } ?v :p? ?v }"), "?v\n<http://ex/a>\n");
}

TEST_F(OperatorsTest, AggregatesOverEmptyGroups) {
  load(R"(@prefix : <http://ex/> .
    :a :p 1 .)");
  expectRows(q("SELECT (COUNT(*) AS ?c) (SUM(?v) AS ?s) (MAX(?v) AS ?m) WHERE { ?x :none ?v }"),
             "?c\t?s\t?m\n0\t0\t\n");
  expectRows(q("SELECT ?x (COUNT(*) AS ?c) WHERE { ?x :none ?v } GROUP BY ?x"), "?x\t?c\n");
}

TEST_F(OperatorsTest, GroupByWithAllAggregates) {
  load(R"(@prefix : <http://ex/> .
    :a :v 1 , 2 , 3 . :b :v 4 . :b :v 4.0 .)");
  expectRows(
      q("SELECT ?s (COUNT(?v) AS ?n) (SUM(?v) AS ?sum) (MIN(?v) AS ?min) (MAX(?v) AS ?max) "
        "WHERE { ?s :v ?v } GROUP BY ?s"),
      "?s\t?n\t?sum\t?min\t?max\n<http://ex/a>\t3\t6\t1\t3\n<http://ex/b>\t2\t8.0\t4\t4.0\n");
  expectRows(q("SELECT (GROUP_CONCAT(?v; SEPARATOR=\"|\") AS ?g) (COUNT(DISTINCT ?s) AS ?d) "
               "WHERE { ?s :v ?v FILTER(?s = :a) }"),
             "?g\t?d\n\"1|2|3\"\t1\n");
  expectRows(q("SELECT (AVG(?v) AS ?avg) WHERE { :a :v ?v }"), "?avg\n2.0\n");
}

TEST_F(OperatorsTest, OrderByMixedTypesFollowsSparqlTermOrder) {
  load(R"(@prefix : <http://ex/> .
    :r1 :v _:b . :r2 :v :iri . :r3 :v "str" . :r4 :v 2 . :r5 :v 10 . :r6 :v 3.5 . :r7 :w 0 .)");
  expectRows(q("SELECT ?r WHERE { ?r ?p ?o OPTIONAL { ?r :v ?v } } ORDER BY ?v ?r"),
             "?r\n<http://ex/r7>\n<http://ex/r1>\n<http://ex/r2>\n<http://ex/r3>\n"
             "<http://ex/r4>\n<http://ex/r6>\n<http://ex/r5>\n",
             true);
  expectRows(q("SELECT ?r WHERE { ?r :v ?v FILTER(isNumeric(?v)) } ORDER BY DESC(?v) LIMIT 2"),
             "?r\n<http://ex/r5>\n<http://ex/r6>\n", true);
}

TEST_F(OperatorsTest, DistinctLimitOffset) {
  load(R"(@prefix : <http://ex/> .
    :a :p 1 , 2 . :b :p 1 .)");
  expectRows(q("SELECT DISTINCT ?s WHERE { ?s :p ?o }"), "?s\n<http://ex/a>\n<http://ex/b>\n");
  expectRows(q("SELECT ?o WHERE { ?s :p ?o } ORDER BY ?o ?s OFFSET 1 LIMIT 1"), "?o\n1\n", true);
  expectRows(q("SELECT ?o WHERE { ?s :p ?o } LIMIT 0"), "?o\n");
}

TEST_F(OperatorsTest, UnionDefaultGraphVersusStoreDefaultGraph) {
  load(R"(@prefix : <http://ex/> .
    :a :p 1 .
    :g1 { :b :p 2 . :a :p 1 . }
    :g2 { :c :p 3 . })");
  expectRows(q("SELECT ?s WHERE { ?s :p ?o }"), "?s\n<http://ex/a>\n");
  QueryOptions all;
  all.unionDefaultGraph = true;
  // The same triple in two graphs counts once in the merged default graph.
  expectRows(q("SELECT ?s WHERE { ?s :p ?o }"), "?s\n<http://ex/a>\n<http://ex/b>\n<http://ex/c>\n",
             false, all);
  expectRows(q("SELECT ?g ?s WHERE { GRAPH ?g { ?s :p ?o } }"),
             "?g\t?s\n<http://ex/g1>\t<http://ex/b>\n<http://ex/g1>\t<http://ex/a>\n"
             "<http://ex/g2>\t<http://ex/c>\n");
  expectRows(q("SELECT ?s FROM :g2 WHERE { ?s :p ?o }"), "?s\n<http://ex/c>\n");
  expectRows(q("SELECT ?g ?s FROM NAMED :g2 WHERE { GRAPH ?g { ?s :p ?o } }"),
             "?g\t?s\n<http://ex/g2>\t<http://ex/c>\n");
  expectRows(q("SELECT ?g WHERE { GRAPH ?g { } }"), "?g\n<http://ex/g1>\n<http://ex/g2>\n");
  expectRows(q("SELECT ?s WHERE { GRAPH :g1 { ?s :p 2 } }"), "?s\n<http://ex/b>\n");
}

TEST_F(OperatorsTest, RangeFiltersUseInlineIdsAndStillSeeNonCanonicalLiterals) {
  load(R"(@prefix : <http://ex/> . @prefix xsd: <http://www.w3.org/2001/XMLSchema#> .
    :e1 :t "2024-01-01T10:00:00Z"^^xsd:dateTime .
    :e2 :t "2024-01-01T12:00:00+01:00"^^xsd:dateTime .
    :e3 :t "2024-01-01T15:00:00Z"^^xsd:dateTime .
    :n1 :v 5 . :n2 :v "07"^^xsd:integer . :n3 :v 7.5 . :n4 :v 20 .)");
  const std::string window =
      q("PREFIX xsd: <http://www.w3.org/2001/XMLSchema#>\n"
        "SELECT ?e WHERE { ?e :t ?t FILTER(?t >= \"2024-01-01T09:00:00Z\"^^xsd:dateTime && "
        "?t < \"2024-01-01T12:00:00Z\"^^xsd:dateTime) }");
  expectRows(window, "?e\n<http://ex/e1>\n<http://ex/e2>\n");
  EXPECT_NE(explain(window).find("range("), std::string::npos) << explain(window);
  expectRows(q("SELECT ?n WHERE { ?n :v ?v FILTER(?v > 6 && ?v <= 10) }"),
             "?n\n<http://ex/n2>\n<http://ex/n3>\n");
}

TEST_F(OperatorsTest, SubSelectBindingsJoinTheOuterPattern) {
  load(R"(@prefix : <http://ex/> .
    :a :t 1 , 5 . :b :t 3 . :a :label "A" . :b :label "B" .)");
  expectRows(
      q("SELECT ?s ?l ?m WHERE { { SELECT ?s (MAX(?t) AS ?m) WHERE { ?s :t ?t } GROUP BY ?s } "
        "?s :label ?l }"),
      "?s\t?l\t?m\n<http://ex/a>\t\"A\"\t5\n<http://ex/b>\t\"B\"\t3\n");
  // Variables the sub-select does not project stay invisible outside.
  expectRows(q("SELECT ?s ?t WHERE { { SELECT ?s WHERE { ?s :t ?t } LIMIT 1 } :b :t ?t }"),
             "?s\t?t\n<http://ex/a>\t3\n");
}

TEST_F(OperatorsTest, ExistsAndNotExists) {
  load(R"(@prefix : <http://ex/> .
    :a :p 1 . :b :p 2 . :a :q 1 .)");
  expectRows(q("SELECT ?s WHERE { ?s :p ?v FILTER EXISTS { ?s :q ?v } }"), "?s\n<http://ex/a>\n");
  expectRows(q("SELECT ?s WHERE { ?s :p ?v FILTER NOT EXISTS { ?s :q ?w } }"),
             "?s\n<http://ex/b>\n");
}

TEST_F(OperatorsTest, BindValuesAndExpressions) {
  load(R"(@prefix : <http://ex/> .
    :a :p 1 . :b :p 2 .)");
  expectRows(q("SELECT ?s ?d WHERE { ?s :p ?v BIND(?v * 2 AS ?d) }"),
             "?s\t?d\n<http://ex/a>\t2\n<http://ex/b>\t4\n");
  expectRows(q("SELECT ?s WHERE { VALUES ?v { 2 3 } ?s :p ?v }"), "?s\n<http://ex/b>\n");
  // A computed value equal to a stored term joins with it.
  expectRows(q("SELECT ?s WHERE { BIND(1 + 1 AS ?v) ?s :p ?v }"), "?s\n<http://ex/b>\n");
}

TEST_F(OperatorsTest, AskConstructDescribe) {
  load(R"(@prefix : <http://ex/> .
    :a :p 1 ; :q [ :r 2 ] . :b :p 2 .)");
  EXPECT_TRUE(ask(q("ASK { :a :p 1 }")));
  EXPECT_FALSE(ask(q("ASK { :a :p 2 }")));
  CollectingSink c = run(q("CONSTRUCT { ?s :copy _:n . _:n :v ?o } WHERE { ?s :p ?o }"));
  ASSERT_EQ(c.triples().size(), 4u);
  EXPECT_NE(c.triples()[0][2].value, c.triples()[2][2].value) << "fresh blank node per solution";
  CollectingSink d = run(q("DESCRIBE :a"));
  EXPECT_EQ(d.triples().size(), 3u);  // :a's two triples and the blank node's one
}

TEST_F(OperatorsTest, ConstructSendsEachTripleOnceAndSkipsInvalidOnes) {
  std::string data = "@prefix : <http://ex/> .\n";
  for (int i = 0; i < 600; ++i)
    data += ":s" + std::to_string(i) + " :p " + std::to_string(i % 7) + " ; :q :t .\n";
  data += ":s0 :label \"zero\" .\n";
  load(data);
  // One triple per subject: 600 distinct ones (the set grows several times).
  CollectingSink all = run(q("CONSTRUCT { ?s :r ?o } WHERE { ?s :p ?o }"));
  EXPECT_EQ(all.triples().size(), 600u);
  std::set<std::string> subjects;
  for (const auto& t : all.triples()) subjects.insert(t[0].value);
  EXPECT_EQ(subjects.size(), 600u);
  // Constant subject and predicate: 600 solutions give the seven values once each.
  EXPECT_EQ(run(q("CONSTRUCT { :x :v ?o } WHERE { ?s :p ?o }")).triples().size(), 7u);
  // An unbound variable drops the triple, not the solution's other triples; a literal
  // subject and a non-IRI predicate are not RDF and are dropped.
  CollectingSink mixed =
      run(q("CONSTRUCT { ?s :l ?l . ?s :q :t . ?o :bad ?s . ?s ?o :t } "
            "WHERE { ?s :p ?o OPTIONAL { ?s :label ?l } }"));
  EXPECT_EQ(mixed.triples().size(), 601u);
  // One blank label is one node within a solution and another node in the next.
  CollectingSink blanks = run(q("CONSTRUCT { ?s :b _:n . _:n :v ?o } WHERE { ?s :p ?o }"));
  ASSERT_EQ(blanks.triples().size(), 1200u);
  std::set<std::string> nodes;
  for (std::size_t i = 0; i < blanks.triples().size(); i += 2) {
    EXPECT_EQ(blanks.triples()[i][2].value, blanks.triples()[i + 1][0].value);
    nodes.insert(blanks.triples()[i][2].value);
  }
  EXPECT_EQ(nodes.size(), 600u);
}

TEST_F(OperatorsTest, DeadlineAndServiceErrors) {
  load(R"(@prefix : <http://ex/> .
    :a :p 1 .)");
  QueryOptions late;
  late.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  EXPECT_THROW(run(q("SELECT * WHERE { ?s ?p ?o }"), late), DeadlineExceeded);
  EXPECT_THROW(run(q("SELECT * WHERE { SERVICE <http://remote/> { ?s ?p ?o } }")), EvaluationError);
  expectRows(q("SELECT ?s WHERE { ?s :p 1 SERVICE SILENT <http://remote/> { ?x ?y ?z } }"),
             "?s\n<http://ex/a>\n");
  std::atomic<bool> stop{true};
  QueryOptions cancelled;
  cancelled.cancel = &stop;
  EXPECT_THROW(run(q("SELECT * WHERE { ?s ?p ?o }"), cancelled), QueryCancelled);
}

TEST_F(OperatorsTest, RowLimitTruncates) {
  load(R"(@prefix : <http://ex/> .
    :a :p 1 , 2 , 3 .)");
  QueryOptions o;
  o.rowLimit = 2;
  CollectingSink s = run(q("SELECT ?o WHERE { :a :p ?o }"), o);
  EXPECT_EQ(s.result().table.rows.size(), 2u);
}

}  // namespace
}  // namespace rkg::query::testing

namespace rkg::query::testing {
namespace {

// Enough data for the planner's cost rules to pick hash joins and the scan replay cache.
class LargerStoreTest : public EngineFixture {
 protected:
  void SetUp() override {
    std::string trig =
        "@prefix : <http://ex/> .\n:Sub :subClassOf :Top . :Top :subClassOf :Top .\n";
    for (int i = 0; i < 6000; ++i) {
      std::string e = ":e" + std::to_string(i);
      trig += e + " :type " + (i % 2 ? ":Sub" : ":Top") + " ; :status " +
              (i % 3 == 0 ? ":Failure" : ":Success") + " .\n";
      if (i % 100 == 0) trig += ":obj :mentions " + e + " . :other :mentions " + e + " .\n";
    }
    load(trig);
  }
};

TEST_F(LargerStoreTest, HashJoinedTriplesGiveTheSameCounts) {
  const std::string query =
      "PREFIX : <http://ex/>\nSELECT ?status (COUNT(?ev) AS ?n) WHERE { ?cls :subClassOf* :Top . "
      "?ev :type ?cls ; :status ?status } GROUP BY ?status";
  expectRows(query, "?status\t?n\n<http://ex/Failure>\t2000\n<http://ex/Success>\t4000\n");
  EXPECT_NE(explain(query).find("HashJoin"), std::string::npos) << explain(query);
}

TEST_F(LargerStoreTest, RepeatedProbesReplayFromMemory) {
  // A cross product: the :mentions scan is asked again for every ?x.
  expectRows(
      "PREFIX : <http://ex/>\nSELECT (COUNT(*) AS ?n) WHERE { ?x :mentions ?e . "
      "?y :mentions ?f . ?f :status :Failure }",
      "?n\n4800\n");  // 120 x 40
}

}  // namespace
}  // namespace rkg::query::testing

namespace rkg::query::testing {
namespace {

// Two big scans that the store returns in the same order: the planner merges them.
class MergeJoinTest : public EngineFixture {
 protected:
  void SetUp() override {
    std::string trig = "@prefix : <http://ex/> .\n";
    for (int i = 0; i < 12000; ++i) {
      std::string e = ":e" + std::to_string(i);
      trig += e + " :kind " + (i % 2 ? ":A" : ":B") + " ; :flag " + (i % 3 != 0 ? ":Yes" : ":No") +
              " .\n:hub :link " + e + " .\n";
    }
    // The same triple in two named graphs counts once in the union default graph.
    trig += ":g1 { :e3 :kind :A } :g2 { :e3 :kind :A . :e9 :flag :Yes }\n";
    load(trig);
  }
  static QueryOptions unionGraph() {
    QueryOptions o;
    o.unionDefaultGraph = true;
    return o;
  }
};

TEST_F(MergeJoinTest, SubjectOrderedScansAreMerged) {
  const std::string query =
      "PREFIX : <http://ex/>\nSELECT (COUNT(*) AS ?n) WHERE { ?x :kind :A . ?x :flag :Yes }";
  expectRows(query, "?n\n4000\n");                       // i odd and not divisible by 3
  expectRows(query, "?n\n4001\n", false, unionGraph());  // :e9 is flagged in :g2
  EXPECT_NE(explain(query).find("MergeJoin"), std::string::npos) << explain(query);
}

TEST_F(MergeJoinTest, ObjectOrderedScanMergesWithSubjectOrderedScan) {
  const std::string query =
      "PREFIX : <http://ex/>\nSELECT ?e WHERE { :hub :link ?e . ?e :flag :Yes } ORDER BY ?e";
  CollectingSink s = run(query);
  EXPECT_EQ(s.result().table.rows.size(), 8000u);
  EXPECT_NE(explain(query).find("MergeJoin"), std::string::npos) << explain(query);
  // Same rows as a plan without the merge (a single-use probe per row via VALUES-free EXISTS).
  expectRows(
      "PREFIX : <http://ex/>\nSELECT (COUNT(*) AS ?n) WHERE { :hub :link ?e "
      "FILTER EXISTS { ?e :flag :Yes } }",
      "?n\n8000\n");
}

TEST_F(MergeJoinTest, SeededExistsProbesPerRowInsteadOfMerging) {
  // EXISTS opens its pattern with the outer row as seed, and is planned knowing ?x is bound:
  // two probes per row, not two full scans merged.
  const std::string query =
      "PREFIX : <http://ex/>\nSELECT (COUNT(*) AS ?n) WHERE { ?x :flag :Yes "
      "FILTER EXISTS { ?x :kind :A . ?x :flag :Yes } }";
  expectRows(query, "?n\n4000\n");
  EXPECT_EQ(explain(query).find("MergeJoin"), std::string::npos) << explain(query);
}

}  // namespace
}  // namespace rkg::query::testing
