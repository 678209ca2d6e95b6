// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "query/expr/aggregate.h"
#include "query/expr/order.h"
#include "test_util.h"

namespace rkg::query::expr {
namespace {
using namespace test;

TEST(Order, KindsAndUnbound) {
  Term b = blank("z"), i = iri("http://a"), l = str("a");
  TermView bv = b.view(), iv = i.view(), lv = l.view();
  EXPECT_LT(orderCompare(nullptr, &bv), 0);
  EXPECT_EQ(orderCompare(nullptr, nullptr), 0);
  EXPECT_LT(orderCompare(&bv, &iv), 0);
  EXPECT_LT(orderCompare(&iv, &lv), 0);
  EXPECT_GT(orderCompare(&lv, &bv), 0);
  EXPECT_LT(orderCompare(std::optional<TermView>(), std::optional<TermView>(lv)), 0);
  EXPECT_LT(orderCompare(iri("http://a").view(), iri("http://b").view()), 0);
}

TEST(Order, LiteralsByValue) {
  EXPECT_LT(orderCompare(integer("2").view(), integer("10").view()), 0);
  EXPECT_LT(orderCompare(dec("2.2").view(), dbl("3.0E4").view()), 0);
  EXPECT_GT(orderCompare(dec("2.2").view(), dbl("2E-1").view()), 0);
  EXPECT_LT(orderCompare(dbl("NaN").view(), dbl("-INF").view()), 0);
  EXPECT_LT(orderCompare(dateTime("2000-01-01T12:00:00+05:00").view(), dateTime("2000-01-01T10:00:00Z").view()), 0);
  EXPECT_LT(orderCompare(str("Z").view(), str("a").view()), 0);
  // Equal values of different terms are ordered (stably) but are not equal.
  EXPECT_NE(orderCompare(integer("1").view(), dec("1.0").view()), 0);
  EXPECT_NE(orderCompare(integer("1").view(), integer("01").view()), 0);
  EXPECT_EQ(orderCompare(integer("1").view(), integer("1").view()), 0);
  EXPECT_EQ(orderCompare(lang("a", "en").view(), lang("a", "EN").view()), 0);
}

TEST(Order, SortIsATotalOrder) {
  std::vector<Term> terms = {
      dbl("1E1"),       integer("3"),  str("b"),        lang("b", "en"), iri("http://z"),
      blank("a"),       dec("2.5"),    boolean("true"), boolean("false"), dateTime("2000-01-01T00:00:00Z"),
      xsd("date", "2000-01-01"), str("a"), integer("abc"), lit("x", "http://example/t"), dbl("NaN"),
      integer("03"),    flt("3"),      lang("a", "fr"), iri("http://a"), xsd("dayTimeDuration", "PT1H"),
  };
  std::vector<Term> sorted = terms;
  std::sort(sorted.begin(), sorted.end(), TermOrderLess{});
  for (std::size_t i = 0; i < sorted.size(); ++i)
    for (std::size_t j = 0; j < sorted.size(); ++j) {
      int c = orderCompare(sorted[i].view(), sorted[j].view());
      int d = orderCompare(sorted[j].view(), sorted[i].view());
      EXPECT_EQ(c, -d) << show(sorted[i]) << " vs " << show(sorted[j]);
      if (i < j) {
        EXPECT_LT(c, 0) << show(sorted[i]) << " vs " << show(sorted[j]);
      }
    }
  EXPECT_EQ(show(sorted[0]), "_:a");
  EXPECT_EQ(show(sorted[1]), "<http://a>");
  EXPECT_EQ(show(sorted[3]), "\"a\"");
  // Numbers in value order, NaN first.
  std::vector<std::string> nums;
  for (const auto& t : sorted)
    if (readValue(t).kind == ValueKind::Numeric) nums.push_back(show(t));
  EXPECT_EQ(nums, (std::vector<std::string>{"NaN^^double", "2.5^^decimal", "03^^integer", "3^^float", "3^^integer",
                                            "1E1^^double"}));
}

TEST(Aggregate, SumAndAvg) {
  SumAccumulator s;
  EXPECT_EQ(show(s.result()), "0^^integer");
  for (auto t : {integer("1"), integer("2"), integer("3")}) s.add(t.view());
  EXPECT_EQ(show(s.result()), "6^^integer");
  s.add(dec("0.7"));
  EXPECT_EQ(show(s.result()), "6.7^^decimal");
  s.add(dbl("1E4"));
  EXPECT_EQ(show(s.result()), "1.00067E4^^double");

  SumAccumulator d;
  d.add(dec("0.1"));
  d.add(dec("0.2"));
  EXPECT_EQ(show(d.result()), "0.3^^decimal");

  SumAccumulator e;
  e.add(integer("1"));
  e.add(str("2"));
  EXPECT_EQ(show(e.result()), "ERROR");
  SumAccumulator f;
  f.addError();
  f.add(integer("1"));
  EXPECT_EQ(show(f.result()), "ERROR");

  AvgAccumulator a;
  EXPECT_EQ(show(a.result()), "0^^integer");
  for (auto t : {integer("1"), integer("2"), integer("3"), integer("4")}) a.add(t.view());
  EXPECT_EQ(show(a.result()), "2.5^^decimal");
  AvgAccumulator b;
  for (auto t : {integer("1"), integer("3")}) b.add(t.view());
  EXPECT_EQ(show(b.result()), "2.0^^decimal");
  AvgAccumulator c;
  for (auto t : {dbl("2.5E0"), integer("0"), dec("3.5"), integer("4")}) c.add(t.view());
  EXPECT_EQ(show(c.result()), "2.5E0^^double");
  AvgAccumulator g;
  g.add(integer("1"));
  g.add(blank("b"));
  EXPECT_EQ(show(g.result()), "ERROR");
}

TEST(Aggregate, MinMax) {
  MinMaxAccumulator mx(true), mn(false);
  EXPECT_EQ(show(mx.result()), "ERROR");  // empty group: unbound
  for (auto t : {dbl("2E-1"), dec("2.2"), integer("1")}) {
    mx.add(t.view());
    mn.add(t.view());
  }
  EXPECT_EQ(show(mx.result()), "2.2^^decimal");
  EXPECT_EQ(show(mn.result()), "2E-1^^double");
  MinMaxAccumulator mixed(false);
  for (auto t : {integer("5"), str("a"), iri("http://x"), blank("q")}) mixed.add(t.view());
  EXPECT_EQ(show(mixed.result()), "_:q");
  MinMaxAccumulator mixedMax(true);
  for (auto t : {integer("5"), str("a"), iri("http://x")}) mixedMax.add(t.view());
  EXPECT_EQ(show(mixedMax.result()), "5^^integer");
}

TEST(Aggregate, GroupConcat) {
  GroupConcatAccumulator g;
  EXPECT_EQ(show(g.result()), "\"\"");
  g.add(str("1"));
  g.add(str("22"));
  EXPECT_EQ(show(g.result()), "\"1 22\"");
  GroupConcatAccumulator sep(":");
  for (auto t : {str("aaa"), integer("7"), str("c")}) sep.add(t.view());
  EXPECT_EQ(show(sep.result()), "\"aaa:7:c\"");
  GroupConcatAccumulator langs(", ");
  langs.add(lang("a", "en"));
  langs.add(lang("b", "en"));
  EXPECT_EQ(show(langs.result()), "a, b@en");
  langs.add(str("c"));
  EXPECT_EQ(show(langs.result()), "\"a, b, c\"");
  GroupConcatAccumulator bad;
  bad.add(str("a"));
  bad.add(iri("http://x"));
  EXPECT_EQ(show(bad.result()), "ERROR");
}

}  // namespace
}  // namespace rkg::query::expr
