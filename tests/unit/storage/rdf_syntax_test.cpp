// SPDX-License-Identifier: MIT
// Parsing through serd: prefixes, bases, graphs, blank-node scoping, errors with positions,
// and serializer round trips in all four syntaxes.
#include "storage/rdf_syntax.h"

#include <gtest/gtest.h>

#include "storage/isomorphism.h"
#include "storage/rdf_writer.h"
#include "test_util.h"

using namespace rkg::storage;
using rkg::storage::testing::parseQuads;

TEST(RdfSyntax, TurtlePrefixesBaseAndLiterals) {
  auto q = parseQuads(R"(@prefix ex: <http://e/> . @base <http://b/dir/> .
    ex:s ex:p "a"@en , 5 , "x"^^ex:t ; ex:q <../rel> .)",
                      RdfSyntax::Turtle);
  ASSERT_EQ(q.size(), 4u);
  EXPECT_EQ(q[0].subject, Term::iri("http://e/s"));
  EXPECT_EQ(q[0].object, Term::langLiteral("a", "en"));
  EXPECT_EQ(q[1].object, Term::literal("5", vocab::kXsdInteger));
  EXPECT_EQ(q[2].object, Term::literal("x", "http://e/t"));
  EXPECT_EQ(q[3].object, Term::iri("http://b/rel"));
  EXPECT_TRUE(q[0].graph.value.empty());
}

TEST(RdfSyntax, TrigGraphs) {
  auto q = parseQuads("<http://g> { <http://s> <http://p> <http://o> } <http://s2> <http://p> 1 .");
  ASSERT_EQ(q.size(), 2u);
  EXPECT_EQ(q[0].graph, Term::iri("http://g"));
  EXPECT_TRUE(q[1].graph.value.empty());
}

TEST(RdfSyntax, BlankPrefixScopesLabels) {
  std::vector<std::string> labels;
  for (const char* prefix : {"d1_", "d2_"}) {
    parseString("_:a <http://p> [] .", ParseOptions{RdfSyntax::Turtle, "", prefix},
                [&](const TermView& s, const TermView&, const TermView& o, const TermView&) {
                  labels.emplace_back(s.value);
                  labels.emplace_back(o.value);
                });
  }
  ASSERT_EQ(labels.size(), 4u);
  EXPECT_NE(labels[0], labels[2]);  // the same label in two documents: two nodes
  EXPECT_NE(labels[0], labels[1]);  // [] never clashes with _:a
  EXPECT_EQ(labels[0].rfind("d1_", 0), 0u);
}

TEST(RdfSyntax, ErrorsCarryLineAndColumn) {
  try {
    parseQuads("<http://s> <http://p> <http://o> .\n<http://s> <http://p> \"open .\n",
               RdfSyntax::Turtle);
    FAIL() << "expected a syntax error";
  } catch (const SyntaxError& e) {
    EXPECT_EQ(e.line, 2u);
    EXPECT_GT(e.column, 0u);
  }
}

TEST(RdfSyntax, NQuadsErrorLineCountsEarlierBlocks) {
  std::string doc;
  for (int i = 0; i < 200000; ++i)
    doc += "<http://s" + std::to_string(i) + "> <http://p> \"v\" <http://g> .\n";
  doc += "<http://s> <http://p> bad <http://g> .\n";
  std::string path = std::filesystem::temp_directory_path() / "rkg-nq-error-test.nq";
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    std::fwrite(doc.data(), 1, doc.size(), f);
    std::fclose(f);
  }
  std::uint64_t seen = 0;
  try {
    parseFile(path, ParseOptions{RdfSyntax::NQuads, "", ""},
              [&](const TermView&, const TermView&, const TermView&, const TermView&) { ++seen; });
    FAIL() << "expected a syntax error";
  } catch (const SyntaxError& e) {
    EXPECT_EQ(e.line, 200001u);
  }
  EXPECT_GT(seen, 0u);
  std::filesystem::remove(path);
}

TEST(RdfSyntax, InvalidUnicodeEscapeIsRejected) {
  EXPECT_THROW(parseQuads(R"(<http://s> <http://p> "\ud800" .)", RdfSyntax::Turtle), SyntaxError);
}

TEST(RdfSyntax, SyntaxNames) {
  EXPECT_EQ(syntaxFromExtension("a/b.NQ"), RdfSyntax::NQuads);
  EXPECT_EQ(syntaxFromExtension("x.trig"), RdfSyntax::TriG);
  EXPECT_FALSE(syntaxFromExtension("x.json"));
  EXPECT_EQ(syntaxFromName("turtle"), RdfSyntax::Turtle);
  EXPECT_EQ(syntaxFromMediaType("text/turtle; charset=utf-8"), RdfSyntax::Turtle);
  EXPECT_EQ(mediaType(RdfSyntax::NTriples), "application/n-triples");
}

class WriterRoundTrip : public ::testing::TestWithParam<RdfSyntax> {};

TEST_P(WriterRoundTrip, ParsesBackToAnIsomorphicDataset) {
  const RdfSyntax syntax = GetParam();
  bool quads = syntax == RdfSyntax::NQuads || syntax == RdfSyntax::TriG;
  auto input = parseQuads(std::string(R"(@prefix ex: <http://e/> .
    ex:s ex:p "multi\nline \"quoted\"" , "tab\there"@en-GB , 3.25 , true , [ ex:q _:x ] .
    _:x ex:p ex:o .)") + (quads ? " ex:g { ex:a ex:b \"in graph\" . _:y ex:b ex:a . }" : ""));
  std::string text;
  {
    RdfWriter w(syntax, [&](std::string_view c) { text.append(c); }, {{"ex", "http://e/"}});
    for (const auto& q : input)
      w.write(q.subject.view(), q.predicate.view(), q.object.view(), q.graph.view());
  }
  auto back = parseQuads(text, syntax);
  std::string why;
  EXPECT_TRUE(isomorphic(input, back, &why)) << why << "\n" << text;
}

TEST_P(WriterRoundTrip, IllTypedNumbersAndBooleansParseBack) {
  // serd writes xsd:integer, xsd:boolean and dotted xsd:decimal literals bare, unchecked: an
  // ill-typed one (a store keeps them as written) must still come out readable. Between
  // well-typed ones, so that serd's abbreviation is cut and resumed.
  const RdfSyntax syntax = GetParam();
  const bool quads = syntax == RdfSyntax::NQuads || syntax == RdfSyntax::TriG;
  const std::string g = quads ? "ex:g { " : "", end = quads ? " }" : "";
  auto input = parseQuads(
      "@prefix ex: <http://e/> . @prefix xsd: <http://www.w3.org/2001/XMLSchema#> .\n" + g +
          "ex:s ex:p 1 , \"01x\"^^xsd:integer , \"\"^^xsd:integer , 2 ; ex:q true , "
          "\"TRUE\"^^xsd:boolean , \"1.2.3\"^^xsd:decimal , \"a.5\"^^xsd:decimal , "
          "\"+.5\"^^xsd:decimal , -0.5 , \"-\"^^xsd:integer , [ ex:r \"x\"^^xsd:integer ] ." +
          end + "\nex:t ex:p 3 .",
      syntax == RdfSyntax::Turtle ? RdfSyntax::Turtle : RdfSyntax::TriG);
  ASSERT_EQ(input.size(), 14u);
  std::string text;
  {
    RdfWriter w(syntax, [&](std::string_view c) { text.append(c); }, {{"ex", "http://e/"}});
    for (const auto& q : input)
      w.write(q.subject.view(), q.predicate.view(), q.object.view(), q.graph.view());
  }
  std::vector<TermQuad> back;
  ASSERT_NO_THROW(back = parseQuads(text, syntax)) << text;
  std::string why;
  EXPECT_TRUE(isomorphic(input, back, &why)) << why << "\n" << text;
}

INSTANTIATE_TEST_SUITE_P(AllSyntaxes, WriterRoundTrip,
                         ::testing::Values(RdfSyntax::NTriples, RdfSyntax::NQuads,
                                           RdfSyntax::Turtle, RdfSyntax::TriG));

TEST(RdfSyntax, AnEmptyDocumentHasNoStatementsInEverySyntax) {
  // serd 0.30.16 reads past the end of an empty string: parseString must not hand it one.
  for (RdfSyntax s : {RdfSyntax::NTriples, RdfSyntax::NQuads, RdfSyntax::Turtle, RdfSyntax::TriG})
    EXPECT_TRUE(parseQuads("", s).empty());
}

TEST(RdfSyntax, ANulByteIsAnErrorWithItsPosition) {
  // serd stops at a NUL: without the check the rest of the document would be dropped silently.
  const std::string doc = std::string("<http://s> <http://p> <http://o> .\n<http://s> ") + '\0' +
                          "<http://p> <http://o2> .\n";
  for (RdfSyntax s : {RdfSyntax::NTriples, RdfSyntax::Turtle}) {
    try {
      parseQuads(doc, s);
      FAIL() << "expected a syntax error";
    } catch (const SyntaxError& e) {
      EXPECT_EQ(e.line, 2u);
      EXPECT_EQ(e.column, 12u);
      EXPECT_NE(std::string(e.what()).find("NUL"), std::string::npos) << e.what();
    }
  }
}

namespace {

std::string objectOf(const std::vector<TermQuad>& q) {
  return q.size() == 1 ? q[0].object.value : "<" + std::to_string(q.size()) + " quads>";
}

}  // namespace

TEST(RdfSyntax, AnEscapeRightAfterAQuoteInALongStringIsDecoded) {
  // serd 0.30.16 alone keeps such an escape as written: "x\"\\u0041y" instead of "x\"Ay".
  const std::string p = "<http://s> <http://p> ";
  EXPECT_EQ(objectOf(parseQuads(p + R"("""x"\u0041y""" .)", RdfSyntax::Turtle)), "x\"Ay");
  EXPECT_EQ(objectOf(parseQuads(p + R"('''x'\\y''' .)", RdfSyntax::Turtle)), "x'\\y");
  EXPECT_EQ(objectOf(parseQuads(p + R"("""x"\"""" .)", RdfSyntax::TriG)), "x\"\"");
  EXPECT_EQ(objectOf(parseQuads(p + R"("""x""\ty""" .)", RdfSyntax::Turtle)), "x\"\"\ty");
  EXPECT_EQ(objectOf(parseQuads(p + R"("x\"\u0041" .)", RdfSyntax::Turtle)), "x\"A");
  // Through a file, with the quote as the last byte of serd's first 4 KiB read and of ours.
  for (std::size_t pad : {4096u - 1u, 4096u, 4096u - 2u}) {
    std::string doc = "# " + std::string(pad - 3 - p.size() - 4, '-') + "\n" + p + "\"\"\"x";
    ASSERT_EQ(doc.size(), pad);
    doc += "\"\\u0041y\"\"\" .\n";
    const std::string path = std::filesystem::temp_directory_path() / "rkg-long-escape.ttl";
    {
      std::FILE* f = std::fopen(path.c_str(), "wb");
      std::fwrite(doc.data(), 1, doc.size(), f);
      std::fclose(f);
    }
    std::vector<std::string> objects;
    parseFile(path, ParseOptions{RdfSyntax::Turtle, "", ""},
              [&](const TermView&, const TermView&, const TermView& o, const TermView&) {
                objects.emplace_back(o.value);
              });
    std::filesystem::remove(path);
    ASSERT_EQ(objects.size(), 1u);
    EXPECT_EQ(objects[0], "x\"Ay") << pad;
  }
}

TEST_P(WriterRoundTrip, QuotesBeforeEscapesInLongStringsAndNulsParseBack) {
  // serd writes the first three as long strings with an escape right after a quote; it cut
  // the last at its NUL (U+0000, from "\u0000" in a document).
  const RdfSyntax syntax = GetParam();
  const std::vector<std::string> lexes = {"a\"\\b\nc", "\"\x01\"\n", "C:\\dir \"\\x\"\n'\\'",
                                          std::string("nul \0 inside", 12)};
  std::vector<TermQuad> input;
  for (const std::string& lex : lexes)
    input.push_back({Term::iri("http://e/s"), Term::iri("http://e/p"), Term::literal(lex), {}});
  std::string text;
  {
    RdfWriter w(syntax, [&](std::string_view c) { text.append(c); });
    for (const auto& q : input)
      w.write(q.subject.view(), q.predicate.view(), q.object.view(), q.graph.view());
  }
  std::vector<TermQuad> back;
  ASSERT_NO_THROW(back = parseQuads(text, syntax)) << text;
  std::string why;
  EXPECT_TRUE(isomorphic(input, back, &why)) << why << "\n" << text;
}
