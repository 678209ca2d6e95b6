// SPDX-License-Identifier: MIT
// Inline ids: only canonical forms are inlined, decoding gives back the exact term, and
// numeric order is id order.
#include "storage/term_id.h"

#include <gtest/gtest.h>

using namespace rkg::storage;

namespace {
Term integer(std::string_view v) { return Term::literal(v, vocab::kXsdInteger); }
Term dateTime(std::string_view v) { return Term::literal(v, vocab::kXsdDateTime); }
}  // namespace

TEST(TermId, CanonicalIntegersAreInlinedAndRoundTrip) {
  for (const char* v : {"0", "1", "-1", "42", "-576460752303423487", "576460752303423487"}) {
    auto id = inlineId(integer(v).view());
    ASSERT_TRUE(id) << v;
    EXPECT_EQ(idTag(*id), IdTag::Integer);
    EXPECT_EQ(inlineTerm(*id), integer(v)) << v;
  }
}

TEST(TermId, NonCanonicalIntegersAreNotInlined) {
  for (const char* v : {"01", "+1", "-0", "", "1.0", "abc", "576460752303423488", "1 "})
    EXPECT_FALSE(inlineId(integer(v).view())) << v;
}

TEST(TermId, IntegerOrderIsSignedIdOrder) {
  std::vector<std::int64_t> values = {-1000000, -5, -1, 0, 1, 7, 123456789};
  for (size_t i = 1; i < values.size(); ++i) {
    auto a = *inlineId(integer(std::to_string(values[i - 1])).view());
    auto b = *inlineId(integer(std::to_string(values[i])).view());
    EXPECT_LT(toSql(a), toSql(b));
  }
  auto [lo, hi] = integerIdRange(-5, 7);
  EXPECT_LE(toSql(lo), toSql(*inlineId(integer("-5").view())));
  EXPECT_GE(toSql(hi), toSql(*inlineId(integer("7").view())));
  EXPECT_GT(toSql(lo), toSql(*inlineId(integer("-6").view())));
}

TEST(TermId, UtcDateTimesRoundTripWithTheirFractionDigits) {
  for (const char* v :
       {"2024-03-01T08:00:00Z", "2024-03-01T08:06:30.123Z", "2024-03-01T08:06:30.1Z",
        "2024-03-01T08:06:30.10Z", "1969-12-31T23:59:59.999Z", "0001-01-01T00:00:00Z",
        "2000-02-29T12:00:00Z", "9999-12-31T23:59:59.009Z", "2024-03-01T08:06:30.05Z",
        "2024-03-01T08:06:30.000Z", "0999-10-09T09:09:09Z"}) {
    auto id = inlineId(dateTime(v).view());
    ASSERT_TRUE(id) << v;
    EXPECT_EQ(inlineTerm(*id), dateTime(v)) << v;
  }
}

TEST(TermId, OtherDateTimesStayInTheDictionary) {
  for (const char* v :
       {"2024-03-01T08:00:00", "2024-03-01T08:00:00+01:00", "2024-03-01T08:00:00.1234Z",
        "2023-02-29T00:00:00Z", "2024-03-01T24:00:00Z"})
    EXPECT_FALSE(inlineId(dateTime(v).view())) << v;
}

TEST(TermId, DateTimeRangeCoversAWindow) {
  auto a = *inlineId(dateTime("2024-03-01T08:06:30Z").view());
  auto b = *inlineId(dateTime("2024-03-01T08:06:30.500Z").view());
  auto c = *inlineId(dateTime("2024-03-01T08:09:00.001Z").view());
  EXPECT_LT(toSql(a), toSql(b));
  std::int64_t lo = inlineDateTimeMillis(a), hi = inlineDateTimeMillis(b);
  auto [rlo, rhi] = dateTimeIdRange(lo, hi);
  EXPECT_TRUE(toSql(rlo) <= toSql(a) && toSql(b) <= toSql(rhi));
  EXPECT_GT(toSql(c), toSql(rhi));
}

TEST(TermId, BooleansAndTags) {
  EXPECT_EQ(inlineTerm(*inlineId(Term::literal("true", vocab::kXsdBoolean).view())),
            Term::literal("true", vocab::kXsdBoolean));
  EXPECT_FALSE(inlineId(Term::literal("1", vocab::kXsdBoolean).view()));
  EXPECT_EQ(dictionaryTag(Term::iri("http://x").view()), IdTag::Iri);
  EXPECT_EQ(dictionaryTag(Term::langLiteral("a", "en").view()), IdTag::StringLiteral);
  EXPECT_EQ(dictionaryTag(Term::literal("1.5", vocab::kXsdDecimal).view()), IdTag::TypedLiteral);
}
