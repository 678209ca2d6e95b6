// SPDX-License-Identifier: MIT
#include "query/expr/operators.h"

#include <gtest/gtest.h>

#include <vector>

#include "test_util.h"

namespace rkg::query::expr {
namespace {
using namespace test;

std::string cmp(CompareOp op, const Term& a, const Term& b) {
  auto r = compare(op, a.view(), b.view());
  return r ? (*r ? "true" : "false") : "error";
}

std::string arith(ArithOp op, const Term& a, const Term& b) { return show(arithmetic(op, a.view(), b.view())); }

TEST(Compare, NumericPromotion) {
  EXPECT_EQ(cmp(CompareOp::Eq, integer("1"), dec("1.0")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, integer("01"), integer("1")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, integer("1"), dbl("1.0E0")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, xsd("byte", "3"), xsd("unsignedLong", "3")), "true");
  EXPECT_EQ(cmp(CompareOp::Lt, dec("2.2"), dbl("3.0E4")), "true");
  EXPECT_EQ(cmp(CompareOp::Gt, dec("2.2"), dbl("2E-1")), "true");
  EXPECT_EQ(cmp(CompareOp::Le, flt("1.5"), dec("1.5")), "true");
  EXPECT_EQ(cmp(CompareOp::Ge, integer("-1"), dec("-1.6")), "true");
  EXPECT_EQ(cmp(CompareOp::Ne, integer("1"), integer("2")), "true");
  EXPECT_EQ(cmp(CompareOp::Lt, dec("0.1"), dec("0.10000000000000000000000000001")), "true");
  // NaN: = false, != true, orderings false.
  EXPECT_EQ(cmp(CompareOp::Eq, dbl("NaN"), dbl("NaN")), "false");
  EXPECT_EQ(cmp(CompareOp::Ne, dbl("NaN"), dbl("NaN")), "true");
  EXPECT_EQ(cmp(CompareOp::Lt, dbl("NaN"), integer("1")), "false");
  EXPECT_EQ(cmp(CompareOp::Ge, dbl("NaN"), integer("1")), "false");
  EXPECT_EQ(cmp(CompareOp::Lt, dbl("-INF"), integer("-999999")), "true");
}

TEST(Compare, Strings) {
  EXPECT_EQ(cmp(CompareOp::Eq, str("abc"), lit("abc", v::kXsdString)), "true");
  EXPECT_EQ(cmp(CompareOp::Lt, str("abc"), str("abd")), "true");
  EXPECT_EQ(cmp(CompareOp::Lt, str("Z"), str("a")), "true");
  EXPECT_EQ(cmp(CompareOp::Lt, str("z"), str("\xC3\xA9")), "true");  // code point order
  EXPECT_EQ(cmp(CompareOp::Eq, lang("abc", "en"), lang("abc", "EN")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, lang("abc", "en"), lang("abc", "fr")), "false");
  EXPECT_EQ(cmp(CompareOp::Lt, lang("abc", "en"), lang("abc", "fr")), "error");
  EXPECT_EQ(cmp(CompareOp::Eq, lang("abc", "en"), str("abc")), "false");
  EXPECT_EQ(cmp(CompareOp::Lt, lang("abc", "en"), str("abd")), "error");
  EXPECT_EQ(cmp(CompareOp::Lt, lang("a", "en"), lang("b", "en")), "true");
}

TEST(Compare, BooleansAndMixedKinds) {
  EXPECT_EQ(cmp(CompareOp::Lt, boolean("false"), boolean("true")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, boolean("1"), boolean("true")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, boolean("true"), integer("1")), "false");
  EXPECT_EQ(cmp(CompareOp::Ne, str("1"), integer("1")), "true");
  EXPECT_EQ(cmp(CompareOp::Lt, str("1"), integer("1")), "error");
  EXPECT_EQ(cmp(CompareOp::Eq, iri("http://a"), iri("http://a")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, iri("http://a"), iri("http://b")), "false");
  EXPECT_EQ(cmp(CompareOp::Lt, iri("http://a"), iri("http://b")), "error");
  EXPECT_EQ(cmp(CompareOp::Le, iri("http://a"), iri("http://a")), "error");
  EXPECT_EQ(cmp(CompareOp::Eq, iri("http://a"), str("http://a")), "false");
  EXPECT_EQ(cmp(CompareOp::Eq, blank("x"), blank("x")), "true");
  EXPECT_EQ(cmp(CompareOp::Ne, blank("x"), blank("y")), "true");
}

TEST(Compare, RdfTermEqualForUnknownAndIllTyped) {
  Term a = lit("a", "http://example/t"), a2 = lit("a", "http://example/t"), b = lit("b", "http://example/t");
  EXPECT_EQ(cmp(CompareOp::Eq, a, a2), "true");
  EXPECT_EQ(cmp(CompareOp::Ne, a, a2), "false");
  EXPECT_EQ(cmp(CompareOp::Eq, a, b), "error");
  EXPECT_EQ(cmp(CompareOp::Ne, a, b), "error");
  EXPECT_EQ(cmp(CompareOp::Lt, a, a2), "error");
  EXPECT_EQ(cmp(CompareOp::Eq, a, str("a")), "error");
  EXPECT_EQ(cmp(CompareOp::Eq, integer("abc"), integer("abc")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, integer("abc"), integer("1")), "error");
  EXPECT_EQ(cmp(CompareOp::Eq, xsd("byte", "300"), integer("300")), "error");
  EXPECT_EQ(show(rdfTermEqual(a.view(), b.view()) ? std::optional<Term>(booleanTerm(true)) : std::nullopt),
            "ERROR");
  EXPECT_EQ(rdfTermEqual(iri("http://a").view(), str("x").view()), false);
  EXPECT_EQ(rdfTermEqual(str("x").view(), str("x").view()), true);
}

TEST(Compare, DateTimesWithTimeZones) {
  EXPECT_EQ(cmp(CompareOp::Eq, dateTime("2002-04-02T12:00:00-01:00"), dateTime("2002-04-02T17:00:00+04:00")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, dateTime("2002-04-02T12:00:00Z"), dateTime("2002-04-02T12:00:00+00:00")), "true");
  EXPECT_EQ(cmp(CompareOp::Lt, dateTime("2002-04-02T12:00:00-01:00"), dateTime("2002-04-02T12:00:00Z")), "false");
  EXPECT_EQ(cmp(CompareOp::Gt, dateTime("2002-04-02T12:00:00-01:00"), dateTime("2002-04-02T12:00:00Z")), "true");
  EXPECT_EQ(cmp(CompareOp::Lt, dateTime("2010-06-21T11:28:01.5Z"), dateTime("2010-06-21T11:28:01.50001Z")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, dateTime("1999-12-31T24:00:00Z"), dateTime("2000-01-01T00:00:00Z")), "true");
  // One side without a time zone: decided only outside the +-14h window.
  EXPECT_EQ(cmp(CompareOp::Lt, dateTime("2000-01-01T00:00:00Z"), dateTime("2000-01-02T00:00:00")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, dateTime("2000-01-01T00:00:00Z"), dateTime("2000-01-02T00:00:00")), "false");
  EXPECT_EQ(cmp(CompareOp::Lt, dateTime("2000-01-01T12:00:00Z"), dateTime("2000-01-01T12:00:00")), "error");
  EXPECT_EQ(cmp(CompareOp::Eq, dateTime("2000-01-01T12:00:00Z"), dateTime("2000-01-01T12:00:00")), "error");
  EXPECT_EQ(cmp(CompareOp::Gt, dateTime("2000-01-02T02:00:01"), dateTime("2000-01-01T12:00:00Z")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, dateTime("2000-01-01T12:00:00"), dateTime("2000-01-01T12:00:00")), "true");
  EXPECT_EQ(cmp(CompareOp::Lt, xsd("date", "2004-12-24Z"), xsd("date", "2004-12-25-05:00")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, xsd("time", "08:00:00+09:00"), xsd("time", "17:00:00-06:00")), "false");
  EXPECT_EQ(cmp(CompareOp::Eq, xsd("time", "21:30:00+10:30"), xsd("time", "06:00:00-05:00")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, dateTime("2004-12-24T00:00:00Z"), xsd("date", "2004-12-24Z")), "false");
  EXPECT_EQ(cmp(CompareOp::Lt, dateTime("2004-12-24T00:00:00Z"), xsd("date", "2004-12-24Z")), "error");
}

TEST(Compare, Durations) {
  EXPECT_EQ(cmp(CompareOp::Lt, xsd("dayTimeDuration", "PT23H"), xsd("dayTimeDuration", "P1D")), "true");
  EXPECT_EQ(cmp(CompareOp::Eq, xsd("dayTimeDuration", "PT24H"), xsd("dayTimeDuration", "P1D")), "true");
  EXPECT_EQ(cmp(CompareOp::Gt, xsd("yearMonthDuration", "P1Y1M"), xsd("yearMonthDuration", "P13M")), "false");
  EXPECT_EQ(cmp(CompareOp::Eq, xsd("duration", "P1Y"), xsd("yearMonthDuration", "P12M")), "true");
  EXPECT_EQ(cmp(CompareOp::Lt, xsd("duration", "P1Y"), xsd("duration", "P2Y")), "error");
}

TEST(Arithmetic, ResultTypes) {
  EXPECT_EQ(arith(ArithOp::Add, integer("1"), integer("2")), "3^^integer");
  EXPECT_EQ(arith(ArithOp::Add, xsd("byte", "100"), xsd("byte", "100")), "200^^integer");
  EXPECT_EQ(arith(ArithOp::Add, integer("1"), dec("2.0")), "3.0^^decimal");
  EXPECT_EQ(arith(ArithOp::Add, dec("0.1"), dec("0.2")), "0.3^^decimal");
  EXPECT_EQ(arith(ArithOp::Sub, dec("0.3"), dec("0.1")), "0.2^^decimal");
  EXPECT_EQ(arith(ArithOp::Mul, dec("1.5"), integer("2")), "3.0^^decimal");
  EXPECT_EQ(arith(ArithOp::Div, integer("1"), integer("2")), "0.5^^decimal");
  EXPECT_EQ(arith(ArithOp::Div, integer("4"), integer("2")), "2.0^^decimal");
  EXPECT_EQ(arith(ArithOp::Div, integer("2"), integer("0")), "ERROR");
  EXPECT_EQ(arith(ArithOp::Div, dec("2.5"), dec("0.0")), "ERROR");
  EXPECT_EQ(arith(ArithOp::Add, flt("1.5"), integer("1")), "2.5E0^^float");
  EXPECT_EQ(arith(ArithOp::Add, flt("0.1"), dbl("0")), show(doubleTerm(static_cast<double>(0.1f))));
  EXPECT_EQ(arith(ArithOp::Add, dbl("1E2"), dec("0.5")), "1.005E2^^double");
  EXPECT_EQ(arith(ArithOp::Div, dbl("1"), integer("0")), "INF^^double");
  EXPECT_EQ(arith(ArithOp::Div, dbl("-1"), integer("0")), "-INF^^double");
  EXPECT_EQ(arith(ArithOp::Div, dbl("0"), integer("0")), "NaN^^double");
  EXPECT_EQ(arith(ArithOp::Div, flt("1"), flt("0")), "INF^^float");
  EXPECT_EQ(arith(ArithOp::Mul, integer("9223372036854775807"), integer("10")), "92233720368547758070^^integer");
  EXPECT_EQ(arith(ArithOp::Add, str("1"), integer("1")), "ERROR");
  EXPECT_EQ(arith(ArithOp::Add, integer("x"), integer("1")), "ERROR");
  EXPECT_EQ(arith(ArithOp::Add, iri("http://a"), integer("1")), "ERROR");
  EXPECT_EQ(arith(ArithOp::Add, boolean("true"), integer("1")), "ERROR");
  EXPECT_EQ(show(unaryMinus(integer("5").view())), "-5^^integer");
  EXPECT_EQ(show(unaryMinus(dec("-0.5").view())), "0.5^^decimal");
  EXPECT_EQ(show(unaryMinus(dbl("1E0").view())), "-1.0E0^^double");
  EXPECT_EQ(show(unaryMinus(str("1").view())), "ERROR");
  EXPECT_EQ(show(unaryPlus(integer("07").view())), "07^^integer");
  EXPECT_EQ(show(unaryPlus(str("1").view())), "ERROR");
}

TEST(Arithmetic, DatesAndDurations) {
  EXPECT_EQ(arith(ArithOp::Sub, dateTime("2000-10-30T06:12:00-05:00"), dateTime("1999-11-28T09:00:00Z")),
            "P337DT2H12M^^dayTimeDuration");
  EXPECT_EQ(arith(ArithOp::Sub, dateTime("2000-01-01T00:00:00Z"), dateTime("2000-01-01T00:00:01.5Z")),
            "-PT1.5S^^dayTimeDuration");
  EXPECT_EQ(arith(ArithOp::Add, dateTime("2000-01-31T23:00:00Z"), xsd("dayTimeDuration", "PT2H")),
            "2000-02-01T01:00:00Z^^dateTime");
  EXPECT_EQ(arith(ArithOp::Sub, dateTime("2000-03-01T00:30:00+05:00"), xsd("dayTimeDuration", "PT1H")),
            "2000-02-29T23:30:00+05:00^^dateTime");
  EXPECT_EQ(arith(ArithOp::Add, dateTime("2000-01-31T00:00:00"), xsd("yearMonthDuration", "P1M")),
            "2000-02-29T00:00:00^^dateTime");
  EXPECT_EQ(arith(ArithOp::Add, xsd("yearMonthDuration", "P1M"), dateTime("2001-01-31T00:00:00")),
            "2001-02-28T00:00:00^^dateTime");
  EXPECT_EQ(arith(ArithOp::Add, xsd("date", "2000-12-31Z"), xsd("dayTimeDuration", "P1D")), "2001-01-01Z^^date");
  EXPECT_EQ(arith(ArithOp::Add, xsd("time", "23:30:00"), xsd("dayTimeDuration", "PT1H")), "00:30:00^^time");
  EXPECT_EQ(arith(ArithOp::Add, xsd("dayTimeDuration", "PT1H"), xsd("dayTimeDuration", "PT30M")),
            "PT1H30M^^dayTimeDuration");
  EXPECT_EQ(arith(ArithOp::Sub, xsd("yearMonthDuration", "P1Y"), xsd("yearMonthDuration", "P13M")),
            "-P1M^^yearMonthDuration");
  EXPECT_EQ(arith(ArithOp::Add, xsd("yearMonthDuration", "P1Y"), xsd("dayTimeDuration", "PT1H")), "ERROR");
  EXPECT_EQ(arith(ArithOp::Mul, dateTime("2000-01-01T00:00:00Z"), integer("2")), "ERROR");
}

TEST(Ebv, Rules) {
  auto ebv = [](const Term& t) {
    auto r = effectiveBooleanValue(t.view());
    return r ? (*r ? "true" : "false") : "error";
  };
  EXPECT_STREQ(ebv(boolean("true")), "true");
  EXPECT_STREQ(ebv(boolean("0")), "false");
  EXPECT_STREQ(ebv(boolean("yes")), "false");  // invalid lexical form
  EXPECT_STREQ(ebv(integer("0")), "false");
  EXPECT_STREQ(ebv(integer("-3")), "true");
  EXPECT_STREQ(ebv(integer("abc")), "false");
  EXPECT_STREQ(ebv(dec("0.0")), "false");
  EXPECT_STREQ(ebv(dbl("NaN")), "false");
  EXPECT_STREQ(ebv(dbl("1e-300")), "true");
  EXPECT_STREQ(ebv(str("")), "false");
  EXPECT_STREQ(ebv(str("false")), "true");
  EXPECT_STREQ(ebv(lang("x", "en")), "true");
  EXPECT_STREQ(ebv(iri("http://a")), "error");
  EXPECT_STREQ(ebv(blank("b")), "error");
  EXPECT_STREQ(ebv(dateTime("2000-01-01T00:00:00Z")), "error");
  EXPECT_STREQ(ebv(lit("x", "http://example/t")), "error");
}

TEST(Logic, ThreeValued) {
  EXPECT_EQ(logicalOr(Tri::Error, Tri::True), Tri::True);
  EXPECT_EQ(logicalOr(Tri::True, Tri::Error), Tri::True);
  EXPECT_EQ(logicalOr(Tri::Error, Tri::False), Tri::Error);
  EXPECT_EQ(logicalOr(Tri::False, Tri::False), Tri::False);
  EXPECT_EQ(logicalAnd(Tri::Error, Tri::False), Tri::False);
  EXPECT_EQ(logicalAnd(Tri::False, Tri::Error), Tri::False);
  EXPECT_EQ(logicalAnd(Tri::True, Tri::Error), Tri::Error);
  EXPECT_EQ(logicalAnd(Tri::True, Tri::True), Tri::True);
  EXPECT_EQ(logicalNot(Tri::Error), Tri::Error);
  EXPECT_EQ(logicalNot(Tri::True), Tri::False);
  EXPECT_EQ(toTri(std::optional<bool>()), Tri::Error);
}

TEST(SameTerm, IsTermIdentity) {
  EXPECT_TRUE(sameTerm(integer("1").view(), integer("1").view()));
  EXPECT_FALSE(sameTerm(integer("1").view(), integer("01").view()));
  EXPECT_FALSE(sameTerm(integer("1").view(), dec("1").view()));
  EXPECT_TRUE(sameTerm(lang("a", "en").view(), lang("a", "EN").view()));
  EXPECT_FALSE(sameTerm(iri("x").view(), str("x").view()));
  EXPECT_FALSE(sameTerm(blank("x").view(), iri("x").view()));
}

TEST(InList, ErrorsAndMatches) {
  std::vector<TermView> list;
  Term a = integer("1"), b = str("x"), c = dec("2.0"), u = lit("q", "http://example/t");
  list = {b.view(), c.view()};
  EXPECT_EQ(inList(integer("2").view(), list), Tri::True);
  EXPECT_EQ(inList(integer("3").view(), list), Tri::False);
  list = {u.view(), a.view()};
  EXPECT_EQ(inList(integer("1").view(), list), Tri::True);  // a match wins over an error
  EXPECT_EQ(inList(integer("2").view(), list), Tri::Error);
  EXPECT_EQ(logicalNot(inList(integer("2").view(), list)), Tri::Error);
  std::vector<std::optional<TermView>> withErr = {std::nullopt, a.view()};
  EXPECT_EQ(inList(integer("1").view(), withErr), Tri::True);
  EXPECT_EQ(inList(integer("5").view(), withErr), Tri::Error);
  EXPECT_EQ(inList(integer("5").view(), std::span<const TermView>()), Tri::False);
}

}  // namespace
}  // namespace rkg::query::expr
