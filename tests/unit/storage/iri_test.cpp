// SPDX-License-Identifier: MIT
// RFC 3986 §5.4 reference resolution examples and UTF-8 validation.
#include "storage/iri.h"

#include <gtest/gtest.h>

using namespace rkg::storage;

TEST(Iri, Rfc3986NormalExamples) {
  const char* base = "http://a/b/c/d;p?q";
  std::pair<const char*, const char*> cases[] = {{"g:h", "g:h"},
                                                 {"g", "http://a/b/c/g"},
                                                 {"./g", "http://a/b/c/g"},
                                                 {"g/", "http://a/b/c/g/"},
                                                 {"/g", "http://a/g"},
                                                 {"//g", "http://g"},
                                                 {"?y", "http://a/b/c/d;p?y"},
                                                 {"g?y", "http://a/b/c/g?y"},
                                                 {"#s", "http://a/b/c/d;p?q#s"},
                                                 {"", "http://a/b/c/d;p?q"},
                                                 {".", "http://a/b/c/"},
                                                 {"..", "http://a/b/"},
                                                 {"../g", "http://a/b/g"},
                                                 {"../..", "http://a/"},
                                                 {"../../../g", "http://a/g"},
                                                 {"/./g", "http://a/g"},
                                                 {"g.", "http://a/b/c/g."},
                                                 {"./../g", "http://a/b/g"},
                                                 {"g;x=1/../y", "http://a/b/c/y"},
                                                 {"g#s/../x", "http://a/b/c/g#s/../x"}};
  for (auto [ref, want] : cases) EXPECT_EQ(resolveIri(base, ref), want) << ref;
}

TEST(Iri, SchemeDetection) {
  EXPECT_TRUE(hasIriScheme("urn:x"));
  EXPECT_TRUE(hasIriScheme("http://a"));
  EXPECT_FALSE(hasIriScheme("a/b:c"));
  EXPECT_FALSE(hasIriScheme("#frag"));
}

TEST(Iri, Utf8Validation) {
  EXPECT_TRUE(isValidUtf8("plain ascii"));
  EXPECT_TRUE(isValidUtf8("\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80"));
  EXPECT_FALSE(isValidUtf8("\xED\xA0\x80"));  // U+D800
  EXPECT_FALSE(isValidUtf8("\xC0\x80"));      // overlong
  EXPECT_FALSE(isValidUtf8("\xE2\x82"));      // truncated
}

TEST(Iri, AbsoluteIrisHaveASchemeAndNoExcludedCharacters) {
  EXPECT_TRUE(isAbsoluteIri("http://example.org/a#b"));
  EXPECT_TRUE(isAbsoluteIri("urn:x:y"));
  EXPECT_TRUE(isAbsoluteIri("a+b-c.d:e"));
  EXPECT_FALSE(isAbsoluteIri("relative/path"));
  EXPECT_FALSE(isAbsoluteIri("1http://a"));
  for (std::string_view bad :
       {"http://a b", "http://a<b", "http://a>", "http://\"", "http://{", "http://}", "http://|",
        "http://^", "http://`", "http://a\\b", "http://a\nb", "http://a\tb"})
    EXPECT_FALSE(isAbsoluteIri(bad)) << bad;
}
