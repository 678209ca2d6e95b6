// SPDX-License-Identifier: MIT
#include "query/expr/decimal.h"

#include <gtest/gtest.h>

#include <limits>

namespace rkg::query::expr {
namespace {

Decimal D(std::string_view s) {
  auto d = Decimal::parseDecimal(s);
  EXPECT_TRUE(d.has_value()) << s;
  return d.value_or(Decimal());
}

TEST(Decimal, ParsesXsdLexicalForms) {
  EXPECT_EQ(D("1.50").toString(), "1.5");
  EXPECT_EQ(D("+33.3300").toString(), "33.33");
  EXPECT_EQ(D("-.5").toString(), "-0.5");
  EXPECT_EQ(D("5.").toString(), "5");
  EXPECT_EQ(D("-0.0").toString(), "0");
  EXPECT_EQ(D("007").toString(true), "7.0");
  EXPECT_FALSE(Decimal::parseDecimal(""));
  EXPECT_FALSE(Decimal::parseDecimal("."));
  EXPECT_FALSE(Decimal::parseDecimal("1e3"));
  EXPECT_FALSE(Decimal::parseDecimal(" 1"));
  EXPECT_FALSE(Decimal::parseDecimal("1,5"));
  EXPECT_FALSE(Decimal::parseInteger("1.0"));
  EXPECT_TRUE(Decimal::parseInteger("-0012"));
  EXPECT_EQ(Decimal::parseInteger("-0012")->toString(), "-12");
}

TEST(Decimal, ArithmeticIsExact) {
  EXPECT_EQ(D("0.1") + D("0.2"), D("0.3"));
  EXPECT_EQ((D("0.1") + D("0.2")).toString(), "0.3");
  EXPECT_EQ((D("1.10") - D("0.1")).toString(true), "1.0");
  EXPECT_EQ((D("1.5") * D("-2")).toString(), "-3");
  EXPECT_EQ((D("0.001") * D("0.001")).toString(), "0.000001");
  EXPECT_EQ(D("1.0") <=> D("1"), std::strong_ordering::equal);
  EXPECT_LT(D("-2.5"), D("-2.25"));
  EXPECT_LT(D("0.1"), D("0.10000000000000000000000000001"));
}

TEST(Decimal, GrowsBeyondInt64AndShrinksBack) {
  Decimal big = *Decimal::parseInteger("9223372036854775807");
  Decimal sum = big + Decimal(1);
  EXPECT_EQ(sum.toString(), "9223372036854775808");
  EXPECT_FALSE(sum.toInt64());
  Decimal back = sum - Decimal(2);
  EXPECT_EQ(back.toInt64(), 9223372036854775806LL);
  Decimal sq = sum * sum;
  EXPECT_EQ(sq.toString(), "85070591730234615865843651857942052864");
  EXPECT_GT(sq, sum);
  EXPECT_EQ(D("123456789012345678901234567890.123456789").toString(),
            "123456789012345678901234567890.123456789");
  Decimal tiny = D("0.0000000000000000000000000001");
  EXPECT_EQ((tiny + D("1")).toString(), "1.0000000000000000000000000001");
  Decimal copy = sq;
  copy = big;
  EXPECT_EQ(copy, big);
  copy = sq;
  EXPECT_EQ(copy, sq);
}

TEST(Decimal, Division) {
  EXPECT_EQ(Decimal::divide(D("1"), D("4"))->toString(), "0.25");
  EXPECT_EQ(Decimal::divide(D("4"), D("2"))->toString(true), "2.0");
  EXPECT_EQ(Decimal::divide(D("1"), D("3"))->toString(), "0.33333333333333333333");
  EXPECT_EQ(Decimal::divide(D("2"), D("3"))->toString(), "0.66666666666666666667");
  EXPECT_EQ(Decimal::divide(D("-2"), D("3"))->toString(), "-0.66666666666666666667");
  EXPECT_EQ(Decimal::divide(D("10"), D("0.5"))->toString(), "20");
  EXPECT_FALSE(Decimal::divide(D("1"), D("0.0")));
  Decimal big = *Decimal::parseInteger("100000000000000000000000000000");
  EXPECT_EQ(Decimal::divide(big, D("3"))->toString(), "33333333333333333333333333333.33333333333333333333");
  EXPECT_EQ(Decimal::integerDivide(D("7.5"), D("2"))->toString(), "3");
  EXPECT_EQ(Decimal::integerDivide(D("-7"), D("2"))->toString(), "-3");
}

TEST(Decimal, Rounding) {
  EXPECT_EQ(D("2.5").round().toString(), "3");
  EXPECT_EQ(D("-2.5").round().toString(), "-2");
  EXPECT_EQ(D("-2.51").round().toString(), "-3");
  EXPECT_EQ(D("-1.6").ceil().toString(), "-1");
  EXPECT_EQ(D("-1.6").floor().toString(), "-2");
  EXPECT_EQ(D("1.1").ceil().toString(), "2");
  EXPECT_EQ(D("-7.875").truncate().toString(), "-7");
  EXPECT_EQ(D("0.0000000000000000000001").ceil().toString(), "1");
  EXPECT_EQ(D("-0.0000000000000000000001").floor().toString(), "-1");
}

TEST(Decimal, DoubleConversions) {
  EXPECT_EQ(Decimal::fromDouble(0.1)->toString(), "0.1");
  EXPECT_EQ(Decimal::fromDouble(-7.875)->toString(), "-7.875");
  EXPECT_EQ(Decimal::fromDouble(1e20)->toString(), "100000000000000000000");
  EXPECT_EQ(Decimal::fromDouble(1.5e-7)->toString(), "0.00000015");
  EXPECT_EQ(Decimal::fromFloat(1.1f)->toString(), "1.1");
  EXPECT_FALSE(Decimal::fromDouble(std::numeric_limits<double>::infinity()));
  EXPECT_DOUBLE_EQ(D("2.5").toDouble(), 2.5);
  EXPECT_DOUBLE_EQ(D("123456789012345678901234567890").toDouble(), 1.2345678901234568e29);
  EXPECT_EQ(Decimal::parseScientific("1.5E3")->toString(), "1500");
  EXPECT_EQ(Decimal::parseScientific("-25e-3")->toString(), "-0.025");
}

}  // namespace
}  // namespace rkg::query::expr
