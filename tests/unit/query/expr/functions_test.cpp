// SPDX-License-Identifier: MIT
#include "query/expr/functions.h"

#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "query/expr/iri.h"
#include "query/expr/operators.h"
#include "query/expr/order.h"
#include "test_util.h"

namespace rkg::query::expr {
namespace {
using namespace test;

class Functions : public ::testing::Test {
 protected:
  std::string call(Builtin b, std::vector<Term> args) {
    std::vector<TermView> views;
    for (const auto& a : args) views.push_back(a.view());
    return show(callBuiltin(b, views, ctx));
  }
  std::string cast(std::string_view type, const Term& t) {
    auto target = lookupCast(std::string(v::kXsd) + std::string(type));
    if (!target) return "NO CAST";
    return show(castTo(*target, t.view()));
  }
  FunctionContext ctx{"http://example.org/base/doc", 42};
};

TEST_F(Functions, LookupAndArity) {
  EXPECT_EQ(lookupBuiltin("STRLEN"), Builtin::Strlen);
  EXPECT_EQ(lookupBuiltin("ISIRI"), Builtin::IsIri);
  EXPECT_EQ(lookupBuiltin("SAMETERM"), Builtin::SameTerm);
  EXPECT_EQ(lookupBuiltin("ENCODE_FOR_URI"), Builtin::EncodeForUri);
  EXPECT_EQ(lookupBuiltin("NOT EXISTS"), Builtin::NotExists);
  EXPECT_FALSE(lookupBuiltin("strlen"));
  EXPECT_FALSE(lookupBuiltin("FOO"));
  EXPECT_EQ(builtinName(Builtin::IsBlank), "isBLANK");
  EXPECT_TRUE(isSpecialForm(Builtin::Coalesce));
  EXPECT_FALSE(isSpecialForm(Builtin::Concat));
  EXPECT_TRUE(isNonDeterministic(Builtin::Rand));
  EXPECT_EQ(builtinArity(Builtin::Regex).min, 2);
  EXPECT_EQ(builtinArity(Builtin::Regex).max, 3);
  EXPECT_EQ(builtinArity(Builtin::Concat).max, kVariadic);
  EXPECT_EQ(call(Builtin::Strlen, {}), "ERROR");
  EXPECT_EQ(call(Builtin::Strlen, {str("a"), str("b")}), "ERROR");
  EXPECT_EQ(call(Builtin::If, {boolean("true"), str("a"), str("b")}), "ERROR");  // special form
  EXPECT_EQ(lookupCast(v::kXsdInteger), CastTarget::Integer);
  EXPECT_FALSE(lookupCast("http://www.w3.org/2001/XMLSchema#int"));
}

TEST_F(Functions, TermAccessors) {
  EXPECT_EQ(call(Builtin::Str, {iri("http://a/b")}), "\"http://a/b\"");
  EXPECT_EQ(call(Builtin::Str, {lang("chat", "fr")}), "\"chat\"");
  EXPECT_EQ(call(Builtin::Str, {integer("01")}), "\"01\"");
  EXPECT_EQ(call(Builtin::Str, {blank("b")}), "ERROR");
  EXPECT_EQ(call(Builtin::Lang, {lang("chat", "fr")}), "\"fr\"");
  EXPECT_EQ(call(Builtin::Lang, {str("chat")}), "\"\"");
  EXPECT_EQ(call(Builtin::Lang, {iri("http://a")}), "ERROR");
  EXPECT_EQ(call(Builtin::Datatype, {integer("1")}), "<http://www.w3.org/2001/XMLSchema#integer>");
  EXPECT_EQ(call(Builtin::Datatype, {str("a")}), "<http://www.w3.org/2001/XMLSchema#string>");
  EXPECT_EQ(call(Builtin::Datatype, {lang("a", "en")}), "<http://www.w3.org/1999/02/22-rdf-syntax-ns#langString>");
  EXPECT_EQ(call(Builtin::Datatype, {iri("http://a")}), "ERROR");
  EXPECT_EQ(call(Builtin::IsIri, {iri("http://a")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::IsUri, {str("http://a")}), "false^^boolean");
  EXPECT_EQ(call(Builtin::IsBlank, {blank("b")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::IsLiteral, {integer("x")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::IsNumeric, {integer("1")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::IsNumeric, {xsd("unsignedByte", "256")}), "false^^boolean");
  EXPECT_EQ(call(Builtin::IsNumeric, {str("1")}), "false^^boolean");
  EXPECT_EQ(call(Builtin::IsNumeric, {dbl("NaN")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::SameTerm, {integer("1"), integer("1")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::SameTerm, {integer("1"), dec("1")}), "false^^boolean");
}

TEST_F(Functions, LangMatches) {
  EXPECT_EQ(call(Builtin::LangMatches, {str("en-US"), str("en")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::LangMatches, {str("EN"), str("en")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::LangMatches, {str("english"), str("en")}), "false^^boolean");
  EXPECT_EQ(call(Builtin::LangMatches, {str("fr"), str("*")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::LangMatches, {str(""), str("*")}), "false^^boolean");
  EXPECT_EQ(call(Builtin::LangMatches, {str("de-Latn-DE"), str("de-latn")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::LangMatches, {iri("http://en"), str("en")}), "ERROR");
}

TEST_F(Functions, IriAndBnode) {
  EXPECT_EQ(call(Builtin::Iri, {str("uri")}), "<http://example.org/base/uri>");
  EXPECT_EQ(call(Builtin::Uri, {str("../x?y#z")}), "<http://example.org/x?y#z>");
  EXPECT_EQ(call(Builtin::Iri, {str("http://other/a/./b/../c")}), "<http://other/a/./b/../c>");
  EXPECT_EQ(*resolveIri("http://a/b", "http://other/a/./b/../c"), "http://other/a/c");
  EXPECT_EQ(*resolveIri("http://a/b/c/d;p?q", "./g/."), "http://a/b/c/g/");
  EXPECT_EQ(*resolveIri("http://a/b/c/d;p?q", "g;x=1/../y"), "http://a/b/c/y");
  EXPECT_EQ(*resolveIri("http://a/b/c/d;p?q", "/./g"), "http://a/g");
  EXPECT_FALSE(resolveIri("", "g"));
  FunctionContext noBase;
  EXPECT_EQ(show(callBuiltin(Builtin::Iri, {str("rel").view()}, noBase)), "<rel>");
  EXPECT_EQ(call(Builtin::Iri, {iri("http://a")}), "<http://a>");
  EXPECT_EQ(call(Builtin::Iri, {integer("1")}), "ERROR");
  EXPECT_EQ(call(Builtin::Iri, {str("a b")}), "ERROR");
  EXPECT_EQ(call(Builtin::Iri, {lang("x", "en")}), "ERROR");
  EXPECT_EQ(*resolveIri("http://a/b/c/d;p?q", "g"), "http://a/b/c/g");
  EXPECT_EQ(*resolveIri("http://a/b/c/d;p?q", "../../g"), "http://a/g");
  EXPECT_EQ(*resolveIri("http://a/b/c/d;p?q", "//g"), "http://g");
  EXPECT_EQ(*resolveIri("http://a/b/c/d;p?q", "?y"), "http://a/b/c/d;p?y");
  EXPECT_EQ(*resolveIri("http://a/b/c/d;p?q", "#s"), "http://a/b/c/d;p?q#s");
  EXPECT_EQ(*resolveIri("http://a/b/c/d;p?q", ""), "http://a/b/c/d;p?q");
  EXPECT_EQ(*resolveIri("http://a/b/c/d;p?q", "../../../g"), "http://a/g");
  EXPECT_EQ(*resolveIri("http://a", "b"), "http://a/b");

  std::string b1 = call(Builtin::BNode, {}), b2 = call(Builtin::BNode, {});
  EXPECT_EQ(b1.rfind("_:", 0), 0u);
  EXPECT_NE(b1, b2);
  std::string x1 = call(Builtin::BNode, {str("x")}), x2 = call(Builtin::BNode, {str("x")});
  std::string y1 = call(Builtin::BNode, {str("y")});
  EXPECT_EQ(x1, x2);
  EXPECT_NE(x1, y1);
  ctx.beginSolution();
  EXPECT_NE(call(Builtin::BNode, {str("x")}), x1);
  EXPECT_EQ(call(Builtin::BNode, {integer("1")}), "ERROR");
}

TEST_F(Functions, Numeric) {
  EXPECT_EQ(call(Builtin::Abs, {integer("-2")}), "2^^integer");
  EXPECT_EQ(call(Builtin::Abs, {xsd("int", "-2")}), "2^^integer");
  EXPECT_EQ(call(Builtin::Abs, {dec("-1.6")}), "1.6^^decimal");
  EXPECT_EQ(call(Builtin::Abs, {dbl("-1E0")}), "1.0E0^^double");
  EXPECT_EQ(call(Builtin::Abs, {flt("-INF")}), "INF^^float");
  EXPECT_EQ(call(Builtin::Ceil, {dec("2.5")}), "3^^decimal");
  EXPECT_EQ(call(Builtin::Ceil, {dec("-1.6")}), "-1^^decimal");
  EXPECT_EQ(call(Builtin::Ceil, {integer("-1")}), "-1^^integer");
  EXPECT_EQ(call(Builtin::Floor, {dec("-1.6")}), "-2^^decimal");
  EXPECT_EQ(call(Builtin::Floor, {dbl("2.5")}), "2.0E0^^double");
  EXPECT_EQ(call(Builtin::Round, {dec("2.5")}), "3^^decimal");
  EXPECT_EQ(call(Builtin::Round, {dec("-2.5")}), "-2^^decimal");
  EXPECT_EQ(call(Builtin::Round, {dec("1.1")}), "1^^decimal");
  EXPECT_EQ(call(Builtin::Round, {dbl("-0.5")}), "-0.0E0^^double");
  EXPECT_EQ(call(Builtin::Round, {dbl("0.49999999999999994")}), "0.0E0^^double");
  EXPECT_EQ(call(Builtin::Round, {dbl("NaN")}), "NaN^^double");
  EXPECT_EQ(call(Builtin::Round, {str("1")}), "ERROR");
  EXPECT_EQ(call(Builtin::Ceil, {integer("x")}), "ERROR");
  Term r = *callBuiltin(Builtin::Rand, {}, ctx);
  EXPECT_EQ(r.datatype, v::kXsdDouble);
  double d = readValue(r).dbl;
  EXPECT_GE(d, 0.0);
  EXPECT_LT(d, 1.0);
}

TEST_F(Functions, StringBasics) {
  EXPECT_EQ(call(Builtin::Strlen, {str("食べ物")}), "3^^integer");
  EXPECT_EQ(call(Builtin::Strlen, {lang("chat", "fr")}), "4^^integer");
  EXPECT_EQ(call(Builtin::Strlen, {str("\xF0\x9F\x98\x80x")}), "2^^integer");  // non-BMP
  EXPECT_EQ(call(Builtin::Strlen, {integer("12")}), "ERROR");
  EXPECT_EQ(call(Builtin::Ucase, {str("foo")}), "\"FOO\"");
  EXPECT_EQ(call(Builtin::Ucase, {lang("straße", "de")}), "STRASSE@de");
  EXPECT_EQ(call(Builtin::Ucase, {str("\xF0\x90\x90\xA8")}), "\"\xF0\x90\x90\x80\"");  // Deseret, non-BMP
  EXPECT_EQ(call(Builtin::Lcase, {lit("BAR", v::kXsdString)}), "\"bar\"");
  EXPECT_EQ(call(Builtin::Lcase, {str("ÀÉÎ")}), "\"àéî\"");
  EXPECT_EQ(call(Builtin::Lcase, {iri("http://A")}), "ERROR");
  EXPECT_EQ(call(Builtin::EncodeForUri, {str("Los Angeles")}), "\"Los%20Angeles\"");
  EXPECT_EQ(call(Builtin::EncodeForUri, {lang("100% ~a-b_c.d", "en")}), "\"100%25%20~a-b_c.d\"");
  EXPECT_EQ(call(Builtin::EncodeForUri, {str("食")}), "\"%E9%A3%9F\"");
  EXPECT_EQ(call(Builtin::Concat, {}), "\"\"");
  EXPECT_EQ(call(Builtin::Concat, {str("foo"), str("bar")}), "\"foobar\"");
  EXPECT_EQ(call(Builtin::Concat, {lang("foo", "en"), lang("bar", "en")}), "foobar@en");
  EXPECT_EQ(call(Builtin::Concat, {lang("foo", "en"), str("bar")}), "\"foobar\"");
  EXPECT_EQ(call(Builtin::Concat, {lang("foo", "en"), lang("bar", "fr")}), "\"foobar\"");
  EXPECT_EQ(call(Builtin::Concat, {lang("foo", "en")}), "foo@en");
  EXPECT_EQ(call(Builtin::Concat, {str("a"), integer("1")}), "ERROR");
}

TEST_F(Functions, ArgumentCompatibility) {
  EXPECT_EQ(call(Builtin::Contains, {str("abc"), str("b")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Contains, {lang("abc", "en"), str("b")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Contains, {lang("abc", "en"), lang("b", "en")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Contains, {lang("abc", "en"), lang("b", "fr")}), "ERROR");
  EXPECT_EQ(call(Builtin::Contains, {str("abc"), lang("b", "en")}), "ERROR");
  EXPECT_EQ(call(Builtin::Contains, {str("abc"), integer("1")}), "ERROR");
  EXPECT_EQ(call(Builtin::Contains, {str("abc"), str("")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::StrStarts, {str("foobar"), str("foo")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::StrStarts, {str("foobar"), str("bar")}), "false^^boolean");
  EXPECT_EQ(call(Builtin::StrEnds, {lang("foobar", "en"), lit("bar", v::kXsdString)}), "true^^boolean");
  EXPECT_EQ(call(Builtin::StrEnds, {str("ar"), str("bar")}), "false^^boolean");
}

TEST_F(Functions, StrBeforeAfter) {
  EXPECT_EQ(call(Builtin::StrBefore, {str("abc"), str("b")}), "\"a\"");
  EXPECT_EQ(call(Builtin::StrBefore, {lang("abc", "en"), str("bc")}), "a@en");
  EXPECT_EQ(call(Builtin::StrBefore, {lang("abc", "en"), str("z")}), "\"\"");
  EXPECT_EQ(call(Builtin::StrBefore, {lang("abc", "en"), str("")}), "@en");
  EXPECT_EQ(call(Builtin::StrBefore, {lit("abc", v::kXsdString), str("c")}), "\"ab\"");
  EXPECT_EQ(call(Builtin::StrBefore, {str("abc"), lang("b", "cy")}), "ERROR");
  EXPECT_EQ(call(Builtin::StrBefore, {integer("123"), str("2")}), "ERROR");
  EXPECT_EQ(call(Builtin::StrAfter, {str("abc"), str("b")}), "\"c\"");
  EXPECT_EQ(call(Builtin::StrAfter, {lang("abc", "en"), str("ab")}), "c@en");
  EXPECT_EQ(call(Builtin::StrAfter, {lang("abc", "en"), str("")}), "abc@en");
  EXPECT_EQ(call(Builtin::StrAfter, {lang("abc", "en"), str("z")}), "\"\"");
  EXPECT_EQ(call(Builtin::StrAfter, {lang("日本語", "ja"), lang("本", "ja")}), "語@ja");
}

TEST_F(Functions, Substr) {
  EXPECT_EQ(call(Builtin::Substr, {str("motorcar"), integer("6")}), "\"car\"");
  EXPECT_EQ(call(Builtin::Substr, {str("metadata"), integer("4"), integer("3")}), "\"ada\"");
  EXPECT_EQ(call(Builtin::Substr, {lang("foobar", "en"), integer("4"), integer("3")}), "bar@en");
  EXPECT_EQ(call(Builtin::Substr, {str("12345"), dec("1.5"), dec("2.6")}), "\"234\"");
  EXPECT_EQ(call(Builtin::Substr, {str("12345"), integer("0"), integer("3")}), "\"12\"");
  EXPECT_EQ(call(Builtin::Substr, {str("12345"), integer("5"), integer("-3")}), "\"\"");
  EXPECT_EQ(call(Builtin::Substr, {str("12345"), integer("-3"), integer("5")}), "\"1\"");
  EXPECT_EQ(call(Builtin::Substr, {str("12345"), dbl("NaN"), integer("3")}), "\"\"");
  EXPECT_EQ(call(Builtin::Substr, {str("12345"), integer("1"), dbl("NaN")}), "\"\"");
  EXPECT_EQ(call(Builtin::Substr, {str("12345"), dbl("-INF"), dbl("INF")}), "\"\"");
  EXPECT_EQ(call(Builtin::Substr, {str("12345"), integer("-42"), dbl("INF")}), "\"12345\"");
  EXPECT_EQ(call(Builtin::Substr, {str("食べ物"), integer("2")}), "\"べ物\"");
  EXPECT_EQ(call(Builtin::Substr, {str("\xF0\x9F\x98\x80" "ab"), integer("2"), integer("1")}), "\"a\"");
  EXPECT_EQ(call(Builtin::Substr, {str("abc"), str("1")}), "ERROR");
  EXPECT_EQ(call(Builtin::Substr, {integer("123"), integer("1")}), "ERROR");
}

TEST_F(Functions, DateComponents) {
  Term d = dateTime("2010-12-21T15:38:02.25-08:00");
  EXPECT_EQ(call(Builtin::Year, {d}), "2010^^integer");
  EXPECT_EQ(call(Builtin::Month, {d}), "12^^integer");
  EXPECT_EQ(call(Builtin::Day, {d}), "21^^integer");
  EXPECT_EQ(call(Builtin::Hours, {d}), "15^^integer");
  EXPECT_EQ(call(Builtin::Minutes, {d}), "38^^integer");
  EXPECT_EQ(call(Builtin::Seconds, {d}), "2.25^^decimal");
  EXPECT_EQ(call(Builtin::Seconds, {dateTime("2010-06-21T11:28:01Z")}), "1^^decimal");
  EXPECT_EQ(call(Builtin::Timezone, {d}), "-PT8H^^dayTimeDuration");
  EXPECT_EQ(call(Builtin::Timezone, {dateTime("2010-06-21T11:28:01Z")}), "PT0S^^dayTimeDuration");
  EXPECT_EQ(call(Builtin::Timezone, {dateTime("2010-06-21T11:28:01+05:30")}), "PT5H30M^^dayTimeDuration");
  EXPECT_EQ(call(Builtin::Timezone, {dateTime("2011-02-01T01:02:03")}), "ERROR");
  EXPECT_EQ(call(Builtin::Tz, {d}), "\"-08:00\"");
  EXPECT_EQ(call(Builtin::Tz, {dateTime("2010-06-21T11:28:01Z")}), "\"Z\"");
  EXPECT_EQ(call(Builtin::Tz, {dateTime("2011-02-01T01:02:03")}), "\"\"");
  EXPECT_EQ(call(Builtin::Year, {dateTime("-0044-03-15T00:00:00")}), "-44^^integer");
  EXPECT_EQ(call(Builtin::Year, {xsd("date", "2001-02-03")}), "2001^^integer");
  EXPECT_EQ(call(Builtin::Hours, {xsd("time", "13:20:00")}), "13^^integer");
  EXPECT_EQ(call(Builtin::Hours, {xsd("date", "2001-02-03")}), "ERROR");
  EXPECT_EQ(call(Builtin::Year, {str("2010-12-21T15:38:02Z")}), "ERROR");
  EXPECT_EQ(call(Builtin::Year, {dateTime("2010-13-21T15:38:02Z")}), "ERROR");
}

TEST_F(Functions, NowUuid) {
  ctx.setNow(std::chrono::system_clock::time_point(std::chrono::milliseconds(1276864381123)));
  EXPECT_EQ(call(Builtin::Now, {}), "2010-06-18T12:33:01.123Z^^dateTime");
  EXPECT_EQ(call(Builtin::Now, {}), call(Builtin::Now, {}));
  FunctionContext fresh;
  EXPECT_EQ(fresh.now().datatype, v::kXsdDateTime);
  EXPECT_EQ(readValue(fresh.now()).kind, ValueKind::Temporal);
  std::string u = call(Builtin::Uuid, {});
  ASSERT_EQ(u.size(), std::string("<urn:uuid:12345678-1234-4234-8234-123456789012>").size()) << u;
  EXPECT_EQ(u.substr(0, 10), "<urn:uuid:");
  EXPECT_EQ(u[24], '4');
  EXPECT_TRUE(std::string("89ab").find(u[29]) != std::string::npos) << u;
  std::set<std::string> seen;
  for (int i = 0; i < 100; ++i) seen.insert(call(Builtin::StrUuid, {}));
  EXPECT_EQ(seen.size(), 100u);
  EXPECT_EQ(seen.begin()->size(), 38u);  // quoted
}

TEST_F(Functions, Hashes) {
  EXPECT_EQ(call(Builtin::Md5, {str("abc")}), "\"900150983cd24fb0d6963f7d28e17f72\"");
  EXPECT_EQ(call(Builtin::Md5, {lit("abc", v::kXsdString)}), "\"900150983cd24fb0d6963f7d28e17f72\"");
  EXPECT_EQ(call(Builtin::Sha1, {str("abc")}), "\"a9993e364706816aba3e25717850c26c9cd0d89d\"");
  EXPECT_EQ(call(Builtin::Sha256, {str("abc")}),
            "\"ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad\"");
  EXPECT_EQ(call(Builtin::Sha384, {str("abc")}),
            "\"cb00753f45a35e8bb5a03d699ac65007272c32ab0eded1631a8b605a43ff5bed8086072ba1e7cc2358baeca134c825a7\"");
  EXPECT_EQ(call(Builtin::Sha512, {str("abc")}),
            "\"ddaf35a193617abacc417349ae20413112e6fa4e89a97ea20a9eeee64b55d39a2192992a274fc1a836ba3c23a3feebbd454d4423643ce80e2a9ac94fa54ca49f\"");
  // UTF-8 bytes are hashed (W3C hash-unicode: MD5("食べ物")).
  EXPECT_EQ(call(Builtin::Md5, {str("食べ物")}), "\"e7ada485d13b1decf628c9211bc3a97b\"");
  EXPECT_EQ(call(Builtin::Md5, {lang("abc", "en")}), "ERROR");
  EXPECT_EQ(call(Builtin::Sha1, {integer("1")}), "ERROR");
}

TEST_F(Functions, StrLangStrDt) {
  EXPECT_EQ(call(Builtin::StrLang, {str("chat"), str("fr")}), "chat@fr");
  EXPECT_EQ(call(Builtin::StrLang, {str("foo"), str("en-US")}), "foo@en-us");
  EXPECT_EQ(call(Builtin::StrLang, {lit("foo", v::kXsdString), str("en")}), "foo@en");
  EXPECT_EQ(call(Builtin::StrLang, {lang("foo", "en"), str("fr")}), "ERROR");
  EXPECT_EQ(call(Builtin::StrLang, {str("foo"), str("")}), "ERROR");
  EXPECT_EQ(call(Builtin::StrLang, {str("foo"), str("not a tag")}), "ERROR");
  EXPECT_EQ(call(Builtin::StrLang, {integer("1"), str("en")}), "ERROR");
  EXPECT_EQ(call(Builtin::StrDt, {str("123"), iri(v::kXsdInteger)}), "123^^integer");
  EXPECT_EQ(call(Builtin::StrDt, {str("abc"), iri(v::kXsdInteger)}), "abc^^integer");  // ill-typed but a term
  EXPECT_EQ(call(Builtin::StrDt, {str("x"), iri(v::kXsdString)}), "\"x\"");
  EXPECT_EQ(call(Builtin::StrDt, {lang("x", "en"), iri(v::kXsdString)}), "ERROR");
  EXPECT_EQ(call(Builtin::StrDt, {str("x"), str("http://dt")}), "ERROR");
  EXPECT_EQ(call(Builtin::StrDt, {str("x"), iri(v::kRdfLangString)}), "ERROR");
}

TEST_F(Functions, Regex) {
  EXPECT_EQ(call(Builtin::Regex, {str("abracadabra"), str("bra")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("abracadabra"), str("^a.*a$")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("abracadabra"), str("^bra")}), "false^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {lang("Alice", "en"), str("^ali"), str("i")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("ÉCOLE"), str("école"), str("i")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("a\nb"), str("a.b")}), "false^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("a\nb"), str("a.b"), str("s")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("a\nb"), str("^b$")}), "false^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("a\nb"), str("^b$"), str("m")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("ab\n"), str("ab$")}), "false^^boolean");  // $ is end of input
  EXPECT_EQ(call(Builtin::Regex, {str("hello world"), str("hello\\ world"), str("x")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("helloworld"), str("hello world"), str("x")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("a.b*c"), str(".b*"), str("q")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("axbbc"), str(".b*c"), str("q")}), "false^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("A.B"), str("a.b"), str("qi")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("x"), str("(")}), "ERROR");
  EXPECT_EQ(call(Builtin::Regex, {str("x"), str("x"), str("z")}), "ERROR");
  EXPECT_EQ(call(Builtin::Regex, {integer("1"), str("1")}), "ERROR");
  EXPECT_EQ(call(Builtin::Regex, {str("x"), lang("x", "en")}), "ERROR");
  EXPECT_EQ(call(Builtin::Regex, {str("食べ物"), str("^.べ.$")}), "true^^boolean");
  EXPECT_EQ(call(Builtin::Regex, {str("٣"), str("^\\d$")}), "true^^boolean");  // \d is Unicode Nd
  // Compiled once, reused across rows.
  std::size_t before = ctx.regexes().compiledCount();
  for (int i = 0; i < 100; ++i) call(Builtin::Regex, {str("row" + std::to_string(i)), str("^row[0-9]+$")});
  EXPECT_EQ(ctx.regexes().compiledCount(), before + 1);
  for (int i = 0; i < 100; ++i) {
    call(Builtin::Regex, {str("a"), str("a")});
    call(Builtin::Regex, {str("b"), str("b")});
  }
  EXPECT_EQ(ctx.regexes().compiledCount(), before + 3);
}

TEST_F(Functions, Replace) {
  EXPECT_EQ(call(Builtin::Replace, {str("abracadabra"), str("bra"), str("*")}), "\"a*cada*\"");
  EXPECT_EQ(call(Builtin::Replace, {str("abracadabra"), str("a.*a"), str("*")}), "\"*\"");
  EXPECT_EQ(call(Builtin::Replace, {str("abracadabra"), str("a.*?a"), str("*")}), "\"*c*bra\"");
  EXPECT_EQ(call(Builtin::Replace, {str("abracadabra"), str("a"), str("")}), "\"brcdbr\"");
  EXPECT_EQ(call(Builtin::Replace, {str("abracadabra"), str("a(.)"), str("a$1$1")}), "\"abbraccaddabbra\"");
  EXPECT_EQ(call(Builtin::Replace, {str("darted"), str("^(.*?)d(.*)$"), str("$1c$2")}), "\"carted\"");
  EXPECT_EQ(call(Builtin::Replace, {lang("abcd", "en"), str("b"), str("Z")}), "aZcd@en");
  EXPECT_EQ(call(Builtin::Replace, {str("AbcB"), str("b"), str("Z"), str("i")}), "\"AZcZ\"");
  EXPECT_EQ(call(Builtin::Replace, {str("a$b"), str("$"), str("\\$"), str("q")}), "\"a\\$b\"");
  EXPECT_EQ(call(Builtin::Replace, {str("a.b"), str("."), str("$1"), str("q")}), "\"a$1b\"");
  EXPECT_EQ(call(Builtin::Replace, {str("a-b"), str("-"), str("\\$\\\\")}), "\"a$\\b\"");
  EXPECT_EQ(call(Builtin::Replace, {str("abc"), str("(b)|(x)"), str("[$2]")}), "\"a[]c\"");
  EXPECT_EQ(call(Builtin::Replace, {str("abc"), str("b"), str("$")}), "ERROR");
  EXPECT_EQ(call(Builtin::Replace, {str("abc"), str("b"), str("\\n")}), "ERROR");
  EXPECT_EQ(call(Builtin::Replace, {str("abc"), str("x*"), str("-")}), "ERROR");  // matches ""
  EXPECT_EQ(call(Builtin::Replace, {str("abc"), str("("), str("-")}), "ERROR");
  EXPECT_EQ(call(Builtin::Replace, {str("abc"), lang("b", "en"), str("-")}), "ERROR");
  EXPECT_EQ(call(Builtin::Replace, {integer("1"), str("1"), str("-")}), "ERROR");
  EXPECT_EQ(call(Builtin::Replace, {str("食べ物"), str("べ"), str("-")}), "\"食-物\"");
}

TEST_F(Functions, CastToString) {
  EXPECT_EQ(cast("string", iri("http://example.org/z")), "\"http://example.org/z\"");
  EXPECT_EQ(cast("string", str("+33.3300")), "\"+33.3300\"");
  EXPECT_EQ(cast("string", boolean("0")), "\"false\"");
  EXPECT_EQ(cast("string", integer("0")), "\"0\"");
  EXPECT_EQ(cast("string", dec("-1.0")), "\"-1\"");
  EXPECT_EQ(cast("string", dbl("0E1")), "\"0\"");
  EXPECT_EQ(cast("string", flt("1.25")), "\"1.25\"");
  EXPECT_EQ(cast("string", dbl("1E10")), "\"1.0E10\"");
  EXPECT_EQ(cast("string", lit("x", "http://example/t")), "\"x\"");
  EXPECT_EQ(cast("string", lang("chat", "fr")), "\"chat\"");
  EXPECT_EQ(cast("string", integer("abc")), "ERROR");
  EXPECT_EQ(cast("string", blank("b")), "ERROR");
}

TEST_F(Functions, CastToNumbers) {
  // From strings (whitespace is collapsed, the target's lexical space is required).
  EXPECT_EQ(cast("integer", str("13")), "13^^integer");
  EXPECT_EQ(cast("integer", str(" 13 ")), "13^^integer");
  EXPECT_EQ(cast("integer", str("1.5")), "ERROR");
  EXPECT_EQ(cast("integer", str("1E0")), "ERROR");
  EXPECT_EQ(cast("decimal", str("+33.3300")), "33.33^^decimal");
  EXPECT_EQ(cast("decimal", str("1")), "1.0^^decimal");
  EXPECT_EQ(cast("decimal", str("-10.2E3")), "ERROR");
  EXPECT_EQ(cast("double", str("-10.2E3")), "-1.02E4^^double");
  EXPECT_EQ(cast("double", str("INF")), "INF^^double");
  EXPECT_EQ(cast("double", str("string")), "ERROR");
  EXPECT_EQ(cast("float", str("+33.3300")), "3.333E1^^float");
  // From numbers.
  EXPECT_EQ(cast("integer", flt("-7.875")), "-7^^integer");
  EXPECT_EQ(cast("integer", dec("2.5")), "2^^integer");
  EXPECT_EQ(cast("integer", dbl("1E20")), "100000000000000000000^^integer");
  EXPECT_EQ(cast("integer", dbl("NaN")), "ERROR");
  EXPECT_EQ(cast("integer", dbl("INF")), "ERROR");
  EXPECT_EQ(cast("decimal", integer("1")), "1.0^^decimal");
  EXPECT_EQ(cast("decimal", flt("1.25")), "1.25^^decimal");
  EXPECT_EQ(cast("decimal", flt("1.1")), "1.1^^decimal");
  EXPECT_EQ(cast("decimal", dbl("1E0")), "1.0^^decimal");
  EXPECT_EQ(cast("decimal", dbl("-INF")), "ERROR");
  EXPECT_EQ(cast("double", integer("1")), "1.0E0^^double");
  EXPECT_EQ(cast("double", dec("-2.5")), "-2.5E0^^double");
  EXPECT_EQ(cast("float", dbl("1E0")), "1.0E0^^float");
  EXPECT_EQ(cast("float", dbl("1E300")), "INF^^float");
  EXPECT_EQ(cast("integer", xsd("short", "-12")), "-12^^integer");
  // From booleans.
  EXPECT_EQ(cast("integer", boolean("true")), "1^^integer");
  EXPECT_EQ(cast("decimal", boolean("false")), "0.0^^decimal");
  EXPECT_EQ(cast("double", boolean("true")), "1.0E0^^double");
  EXPECT_EQ(cast("float", boolean("0")), "0.0E0^^float");
  // Not castable.
  EXPECT_EQ(cast("integer", iri("http://x")), "ERROR");
  EXPECT_EQ(cast("integer", dateTime("2002-10-10T17:00:00Z")), "ERROR");
  EXPECT_EQ(cast("double", lang("1", "en")), "ERROR");
  EXPECT_EQ(cast("integer", lit("1", "http://example/t")), "ERROR");
  EXPECT_EQ(cast("integer", integer("abc")), "ERROR");
}

TEST_F(Functions, CastToBooleanAndDates) {
  EXPECT_EQ(cast("boolean", str("true")), "true^^boolean");
  EXPECT_EQ(cast("boolean", str("0")), "false^^boolean");
  EXPECT_EQ(cast("boolean", str("1.5")), "ERROR");
  EXPECT_EQ(cast("boolean", str("TRUE")), "ERROR");
  EXPECT_EQ(cast("boolean", integer("-1")), "true^^boolean");
  EXPECT_EQ(cast("boolean", dec("0.0")), "false^^boolean");
  EXPECT_EQ(cast("boolean", dbl("NaN")), "false^^boolean");
  EXPECT_EQ(cast("boolean", flt("1.25")), "true^^boolean");
  EXPECT_EQ(cast("boolean", dateTime("2002-10-10T17:00:00Z")), "ERROR");
  EXPECT_EQ(cast("dateTime", str("2002-10-10T17:00:00Z")), "2002-10-10T17:00:00Z^^dateTime");
  EXPECT_EQ(cast("dateTime", str("2002-10-10T17:00:00+00:00")), "2002-10-10T17:00:00Z^^dateTime");
  EXPECT_EQ(cast("dateTime", str("2002-10-10")), "ERROR");
  EXPECT_EQ(cast("dateTime", dateTime("2002-10-10T17:00:00.500-05:00")), "2002-10-10T17:00:00.5-05:00^^dateTime");
  EXPECT_EQ(cast("dateTime", xsd("date", "2002-10-10Z")), "2002-10-10T00:00:00Z^^dateTime");
  EXPECT_EQ(cast("dateTime", integer("1")), "ERROR");
  EXPECT_EQ(cast("date", dateTime("2002-10-10T17:00:00-05:00")), "2002-10-10-05:00^^date");
  EXPECT_EQ(cast("date", str("2002-10-10")), "2002-10-10^^date");
  EXPECT_EQ(cast("time", dateTime("2002-10-10T17:00:00Z")), "17:00:00Z^^time");
  EXPECT_EQ(cast("time", str("24:00:00")), "00:00:00^^time");
  EXPECT_EQ(cast("time", xsd("date", "2002-10-10")), "ERROR");
}

}  // namespace
}  // namespace rkg::query::expr

namespace rkg::query::expr {
namespace {
using namespace test;

// Every built-in, cast, operator and the order on a spread of valid, ill-typed and odd
// terms: errors come back as values, nothing throws or crashes (run under the sanitizers).
TEST(Robustness, AnyArgumentsGiveValuesOrErrors) {
  std::vector<Term> samples = {
      str(""), str("abc"), lang("abc", "en"), lang("", "fr"), integer("0"), integer("-12"),
      integer("99999999999999999999999"), integer("x"), dec("-0.5"), dec("1."), dbl("NaN"), dbl("-INF"),
      dbl("1e308"), flt("3.4e38"), boolean("true"), boolean("2"), dateTime("2010-06-21T11:28:01.123-08:00"),
      dateTime("2010-06-21T11:28:01"), dateTime("bad"), xsd("date", "-0001-01-01Z"), xsd("time", "24:00:00"),
      xsd("dayTimeDuration", "-P1DT2H3.5S"), xsd("yearMonthDuration", "P99Y"), xsd("duration", "P1Y1D"),
      lit("x", "http://example/t"), iri("http://example/"), iri(""), blank("b"), str("\xFF\xFE bad utf8 \xC3"),
      str("(((["), str("$1\\"), str("*"), xsd("unsignedLong", "18446744073709551615"),
      xsd("date", "999999999-12-31"),
  };
  FunctionContext ctx("http://example.org/", 7);
  std::size_t results = 0;
  auto check = [&](std::optional<Term> r) {
    if (r) ++results;
  };
  for (int bi = 0; bi <= static_cast<int>(Builtin::Replace); ++bi) {
    auto b = static_cast<Builtin>(bi);
    Arity a = builtinArity(b);
    int maxArgs = a.max == kVariadic ? 2 : a.max;
    for (int n = a.min; n <= maxArgs; ++n) {
      std::size_t limit = n == 3 || n == 4 ? 12 : samples.size();
      std::vector<std::size_t> idx(static_cast<std::size_t>(n), 0);
      while (true) {
        std::vector<TermView> args;
        for (auto i : idx) args.push_back(samples[i].view());
        check(callBuiltin(b, args, ctx));
        int k = n - 1;
        while (k >= 0 && ++idx[static_cast<std::size_t>(k)] == limit) idx[static_cast<std::size_t>(k--)] = 0;
        if (k < 0) break;
      }
    }
  }
  for (const auto& x : samples) {
    for (int c = 0; c <= static_cast<int>(CastTarget::Time); ++c) check(castTo(static_cast<CastTarget>(c), x.view()));
    for (const auto& y : samples) {
      for (int op = 0; op <= static_cast<int>(CompareOp::Ge); ++op) compare(static_cast<CompareOp>(op), x.view(), y.view());
      for (int op = 0; op <= static_cast<int>(ArithOp::Div); ++op) check(arithmetic(static_cast<ArithOp>(op), x.view(), y.view()));
      int c1 = orderCompare(x.view(), y.view()), c2 = orderCompare(y.view(), x.view());
      EXPECT_EQ(c1 < 0, c2 > 0) << show(x) << " " << show(y);
    }
    check(unaryMinus(x.view()));
    effectiveBooleanValue(x.view());
  }
  EXPECT_GT(results, 1000u);
}

}  // namespace
}  // namespace rkg::query::expr
