// SPDX-License-Identifier: MIT
#include "query/expr/value.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "test_util.h"

namespace rkg::query::expr {
namespace {
using namespace test;

TEST(Value, ReadsNumbers) {
  Value v = readValue(integer("01"));
  EXPECT_EQ(v.kind, ValueKind::Numeric);
  EXPECT_EQ(v.num, NumType::Integer);
  EXPECT_EQ(v.dec.toInt64(), 1);
  v = readValue(xsd("byte", "-128"));
  EXPECT_EQ(v.kind, ValueKind::Numeric);
  EXPECT_EQ(v.type, XsdType::Byte);
  EXPECT_EQ(readValue(xsd("byte", "128")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(xsd("unsignedLong", "18446744073709551615")).kind, ValueKind::Numeric);
  EXPECT_EQ(readValue(xsd("unsignedLong", "18446744073709551616")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(xsd("positiveInteger", "0")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(xsd("nonPositiveInteger", "0")).kind, ValueKind::Numeric);
  EXPECT_EQ(readValue(xsd("negativeInteger", "-1")).kind, ValueKind::Numeric);
  EXPECT_EQ(readValue(xsd("unsignedByte", "-1")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(xsd("int", "2147483648")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(integer("abc")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(integer(" 1")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(integer("123456789012345678901234567890")).kind, ValueKind::Numeric);
  EXPECT_EQ(readValue(dec("1.")).kind, ValueKind::Numeric);
  EXPECT_EQ(readValue(dec("1e2")).kind, ValueKind::IllTyped);
  v = readValue(dbl("-INF"));
  EXPECT_EQ(v.kind, ValueKind::Numeric);
  EXPECT_TRUE(std::isinf(v.dbl) && v.dbl < 0);
  EXPECT_TRUE(std::isnan(readValue(dbl("NaN")).dbl));
  EXPECT_EQ(readValue(dbl("+INF")).kind, ValueKind::Numeric);
  EXPECT_EQ(readValue(dbl("1e400")).dbl, std::numeric_limits<double>::infinity());
  EXPECT_EQ(readValue(dbl("inf")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(dbl("1.5E")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(dbl(".5e1")).dbl, 5.0);
  EXPECT_EQ(readValue(flt("1.1")).dbl, static_cast<double>(1.1f));
}

TEST(Value, ReadsOtherKinds) {
  EXPECT_EQ(readValue(boolean("1")).boolean, true);
  EXPECT_EQ(readValue(boolean("0")).kind, ValueKind::Boolean);
  EXPECT_EQ(readValue(boolean("TRUE")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(str("x")).kind, ValueKind::String);
  EXPECT_EQ(readValue(lit("x", v::kXsdString)).kind, ValueKind::String);
  EXPECT_EQ(readValue(lang("x", "en")).kind, ValueKind::LangString);
  EXPECT_EQ(readValue(lit("x", "http://example/dt")).kind, ValueKind::Other);
  EXPECT_EQ(readValue(iri("http://x")).kind, ValueKind::Iri);
  EXPECT_EQ(readValue(blank("b")).kind, ValueKind::Blank);
  EXPECT_EQ(readValue(dateTime("2010-06-21T11:28:01Z")).kind, ValueKind::Temporal);
  EXPECT_EQ(readValue(dateTime("2010-02-30T11:28:01Z")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(dateTime("2012-02-29T00:00:00")).kind, ValueKind::Temporal);
  EXPECT_EQ(readValue(dateTime("2011-02-29T00:00:00")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(dateTime("2010-06-21T11:28:01+15:00")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(dateTime("2010-06-21")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(xsd("dateTimeStamp", "2010-06-21T11:28:01")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(xsd("dateTimeStamp", "2010-06-21T11:28:01Z")).kind, ValueKind::Temporal);
  EXPECT_EQ(readValue(xsd("date", "2010-06-21-05:00")).kind, ValueKind::Temporal);
  EXPECT_EQ(readValue(xsd("time", "24:00:00")).kind, ValueKind::Temporal);
  EXPECT_EQ(readValue(xsd("duration", "P1Y2M3DT4H5M6.5S")).kind, ValueKind::Duration);
  EXPECT_EQ(readValue(xsd("duration", "P")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(xsd("duration", "P1DT")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(xsd("dayTimeDuration", "P1Y")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(xsd("yearMonthDuration", "P1D")).kind, ValueKind::IllTyped);
  EXPECT_EQ(readValue(xsd("yearMonthDuration", "-P1Y6M")).dur.months, -18);
}

TEST(Value, CanonicalForms) {
  EXPECT_EQ(show(toTerm(Value::integer(Decimal(-3)))), "-3^^integer");
  EXPECT_EQ(show(toTerm(Value::decimal(Decimal(2)))), "2.0^^decimal");
  EXPECT_EQ(show(toTerm(Value::decimal(Decimal::fromScaled(15, 1)))), "1.5^^decimal");
  EXPECT_EQ(show(toTerm(Value::ofDouble(100))), "1.0E2^^double");
  EXPECT_EQ(show(toTerm(Value::ofDouble(32100))), "3.21E4^^double");
  EXPECT_EQ(show(toTerm(Value::ofDouble(0.4))), "4.0E-1^^double");
  EXPECT_EQ(show(toTerm(Value::ofDouble(0))), "0.0E0^^double");
  EXPECT_EQ(show(toTerm(Value::ofDouble(-1.25e-300))), "-1.25E-300^^double");
  EXPECT_EQ(show(toTerm(Value::ofDouble(std::numeric_limits<double>::infinity()))), "INF^^double");
  EXPECT_EQ(show(toTerm(Value::ofDouble(std::nan("")))), "NaN^^double");
  EXPECT_EQ(show(toTerm(Value::ofFloat(1.1f))), "1.1E0^^float");
  EXPECT_EQ(show(toTerm(Value::ofBool(true))), "true^^boolean");
  // A value read from a term keeps the term exactly as written.
  EXPECT_EQ(show(toTerm(readValue(integer("01")))), "01^^integer");
}

TEST(Value, DateTimeCanonicalAndComponents) {
  auto d = parseDateTime("2010-12-21T15:38:02.5000-08:00");
  ASSERT_TRUE(d);
  std::string s;
  appendDateTime(s, *d);
  EXPECT_EQ(s, "2010-12-21T15:38:02.5-08:00");
  EXPECT_EQ(d->secondsDecimal().toString(), "2.5");
  auto e = parseDateTime("1999-12-31T24:00:00Z");
  ASSERT_TRUE(e);
  s.clear();
  appendDateTime(s, *e);
  EXPECT_EQ(s, "2000-01-01T00:00:00Z");
  auto neg = parseDateTime("-0044-03-15T12:00:00+00:00");
  ASSERT_TRUE(neg);
  s.clear();
  appendDateTime(s, *neg);
  EXPECT_EQ(s, "-0044-03-15T12:00:00Z");
  EXPECT_FALSE(parseDateTime("10000-01-01T00:00:00") == std::nullopt);
  EXPECT_FALSE(parseDateTime("01000-01-01T00:00:00"));
  EXPECT_FALSE(parseDateTime("2010-06-21T11:28:1Z"));
  EXPECT_FALSE(parseDateTime("2010-06-21T11:28:01."));
}

TEST(Value, DurationsCanonical) {
  auto show = [](std::string_view lex, DurationKind k) {
    auto d = parseDuration(lex, k);
    if (!d) return std::string("ERROR");
    std::string s;
    appendDuration(s, *d);
    return s;
  };
  EXPECT_EQ(show("P1Y2M3DT4H5M6.5S", DurationKind::Duration), "P1Y2M3DT4H5M6.5S");
  EXPECT_EQ(show("PT36H", DurationKind::DayTime), "P1DT12H");
  EXPECT_EQ(show("P14M", DurationKind::YearMonth), "P1Y2M");
  EXPECT_EQ(show("-PT0S", DurationKind::DayTime), "PT0S");
  EXPECT_EQ(show("P0Y", DurationKind::YearMonth), "P0M");
  EXPECT_EQ(show("-PT8H", DurationKind::DayTime), "-PT8H");
  EXPECT_EQ(show("PT1.000S", DurationKind::DayTime), "PT1S");
  EXPECT_EQ(show("P1M1Y", DurationKind::Duration), "ERROR");
  EXPECT_EQ(show("P1.5Y", DurationKind::Duration), "ERROR");
}

TEST(Value, CastToStringLexical) {
  auto s = [](const Term& t) { return castToStringLexical(readValue(t)).value_or("ERROR"); };
  EXPECT_EQ(s(dec("1.0")), "1");
  EXPECT_EQ(s(dec("-2.50")), "-2.5");
  EXPECT_EQ(s(integer("+007")), "7");
  EXPECT_EQ(s(dbl("1E0")), "1");
  EXPECT_EQ(s(dbl("0E1")), "0");
  EXPECT_EQ(s(dbl("1.5E-3")), "0.0015");
  EXPECT_EQ(s(dbl("1E7")), "1.0E7");
  EXPECT_EQ(s(dbl("-1.25E-7")), "-1.25E-7");
  EXPECT_EQ(s(flt("1.25")), "1.25");
  EXPECT_EQ(s(flt("-7.875")), "-7.875");
  EXPECT_EQ(s(boolean("0")), "false");
  EXPECT_EQ(s(dateTime("2002-10-10T17:00:00+00:00")), "2002-10-10T17:00:00Z");
  EXPECT_EQ(s(integer("x")), "ERROR");
  EXPECT_EQ(s(lit("x y", "http://example/dt")), "x y");
}

}  // namespace
}  // namespace rkg::query::expr
