// SPDX-License-Identifier: MIT
// Bindings passed sideways: EXISTS patterns planned with the outer row's variables bound,
// UNION branches with BIND or FILTER probed per row by bind joins (and still joined
// correctly), and property paths whose both ends are free not driving a join.
#include <gtest/gtest.h>

#include "tests/unit/query/eval/eval_fixture.h"

namespace rkg::query::testing {
namespace {

constexpr std::string_view kPrefix = "PREFIX : <http://ex/>\n";

std::string q(std::string_view body) { return std::string(kPrefix) + std::string(body); }

// One small tree among many: nodes of kinds R (with :max) and T, most in other trees.
class SidewaysTest : public EngineFixture {
 protected:
  void SetUp() override {
    std::string trig = "@prefix : <http://ex/> .\n";
    for (int t = 0; t < 200; ++t) {
      std::string tree = ":t" + std::to_string(t);
      for (int i = 0; i < 10; ++i) {
        std::string n = ":n" + std::to_string(t) + "_" + std::to_string(i);
        trig += n + " :in " + tree + " ; a " + (i % 3 == 0 ? ":R ; :max 3" : ":T") + " .\n";
        if (i > 0)
          trig += ":n" + std::to_string(t) + "_" + std::to_string((i - 1) / 2) + " :child " + n +
                  " .\n";
        if (i % 4 == 1) trig += n + " :status :Fail .\n";
      }
      trig += tree + " :root :n" + std::to_string(t) + "_0 .\n";
    }
    load(trig);
  }
};

TEST_F(SidewaysTest, UnionBranchesWithBindAreProbedPerRow) {
  const std::string query =
      q("SELECT ?n ?k ?p WHERE { ?n :in :t7 . "
        "{ ?n a :R ; :max ?p BIND(\"r\" AS ?k) } UNION { ?n a :T BIND(\"t\" AS ?k) } }");
  CollectingSink s = run(query);
  EXPECT_EQ(s.result().table.rows.size(), 10u);
  const std::string plan = explain(query);
  EXPECT_EQ(plan.find("HashJoin"), std::string::npos) << plan;
  EXPECT_NE(plan.find("BindJoin"), std::string::npos) << plan;
  expectRows(q("SELECT ?k (COUNT(*) AS ?c) WHERE { ?n :in :t7 . "
               "{ ?n a :R BIND(\"r\" AS ?k) } UNION { ?n a :T BIND(\"t\" AS ?k) } } GROUP BY ?k"),
             "?k\t?c\n\"r\"\t4\n\"t\"\t6\n");
}

TEST_F(SidewaysTest, ProbedBindJoinsOnItsVariable) {
  // The seed binds ?k: a BIND computing another value is incompatible, as in the join.
  expectRows(q("SELECT ?k (COUNT(*) AS ?c) WHERE { VALUES ?k { \"r\" \"x\" } "
               "{ ?n :in :t7 ; a :R BIND(\"r\" AS ?k) } } GROUP BY ?k"),
             "?k\t?c\n\"r\"\t4\n");
  // A BIND reading a variable its group does not bind is not probed: ?v is unbound there.
  expectRows(q("SELECT (COUNT(?z) AS ?c) WHERE { :t7 :root ?v . "
               "{ ?n :in :t7 BIND(?v AS ?z) } }"),
             "?c\n0\n");
}

TEST_F(SidewaysTest, FilterInsideAGroupSeesOnlyItsGroup) {
  expectRows(q("SELECT (COUNT(*) AS ?c) WHERE { :t7 :root ?r . "
               "{ ?n :in :t7 FILTER(?n != ?r) } }"),
             "?c\n0\n");  // ?r is unbound inside the group: the comparison is an error
  expectRows(q("SELECT (COUNT(*) AS ?c) WHERE { ?n :in :t7 . { ?n a :T FILTER(?n != :n7_1) } }"),
             "?c\n5\n");
}

TEST_F(SidewaysTest, NotExistsIsPlannedWithTheOuterRowBound) {
  // Trees without a failed node: none (every tree has :n_1 failing) but the answer must not
  // depend on the order the pattern was planned in.
  const std::string query =
      q("SELECT (COUNT(?t) AS ?c) WHERE { ?t :root ?r . "
        "FILTER NOT EXISTS { ?n :in ?t ; :status :Fail } }");
  expectRows(query, "?c\n0\n");
  expectRows(q("SELECT (COUNT(?n) AS ?c) WHERE { ?n :in :t3 . "
               "FILTER NOT EXISTS { ?n :status :Fail } }"),
             "?c\n7\n");
  // The EXISTS block scans by ?t (bound), not all failures first.
  const std::string plan = explain(query);
  const auto exists = plan.find("Exists");
  ASSERT_NE(exists, std::string::npos) << plan;
  const auto byTree = plan.find("?n <http://ex/in> ?t", exists);
  const auto byStatus = plan.find("?n <http://ex/status> <http://ex/Fail>", exists);
  ASSERT_NE(byTree, std::string::npos) << plan;
  ASSERT_NE(byStatus, std::string::npos) << plan;
  EXPECT_LT(byTree, byStatus) << plan;
}

TEST_F(SidewaysTest, MinusOverFewRowsProbesTheRightSide) {
  const std::string query = q("SELECT ?n WHERE { ?n :in :t7 . MINUS { ?n :status :Fail } }");
  expectRows(q("SELECT (COUNT(*) AS ?c) WHERE { ?n :in :t7 . MINUS { ?n :status :Fail } }"),
             "?c\n7\n");
  const std::string plan = explain(query);
  EXPECT_NE(plan.find("Minus probe"), std::string::npos) << plan;
  // Probed with the whole left row: a right solution that disagrees on another variable the
  // left binds removes nothing; one that agrees removes the row.
  expectRows(q("SELECT (COUNT(*) AS ?c) WHERE { ?n :in :t7 ; a ?k . "
               "MINUS { ?n :status ?k } }"),
             "?c\n10\n");
  expectRows(q("SELECT (COUNT(*) AS ?c) WHERE { ?n :in :t7 . BIND(:Fail AS ?s) "
               "MINUS { ?n :status ?s } }"),
             "?c\n7\n");
}

TEST_F(SidewaysTest, ZeroLengthPathWithFreeEndsDoesNotDriveTheJoin) {
  const std::string query = q("SELECT ?n ?m WHERE { :t7 :root/:child* ?n . ?n :child? ?m }");
  CollectingSink s = run(query);
  EXPECT_EQ(s.result().table.rows.size(), 19u);  // 10 nodes with themselves, 9 child links
  const std::string plan = explain(query);
  const auto star = plan.find("path* <http://ex/child>");
  const auto opt = plan.find("path? <http://ex/child>");
  ASSERT_NE(star, std::string::npos) << plan;
  ASSERT_NE(opt, std::string::npos) << plan;
  EXPECT_LT(star, opt) << plan;
}

}  // namespace
}  // namespace rkg::query::testing
