// SPDX-License-Identifier: MIT
// The results writers: exact output, escaping, unbound values, ASK, streaming, allocation.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "alloc_counter.h"
#include "query/results/detail/escape.h"
#include "query/results/writer.h"

namespace rkg::query::results {
namespace {

namespace vocab = storage::vocab;

TermView iri(std::string_view v) { return {storage::TermKind::Iri, v, {}, {}}; }
TermView bnode(std::string_view v) { return {storage::TermKind::Blank, v, {}, {}}; }
TermView lit(std::string_view v, std::string_view dt = vocab::kXsdString) {
  return {storage::TermKind::Literal, v, dt, {}};
}
TermView lang(std::string_view v, std::string_view tag) {
  return {storage::TermKind::Literal, v, vocab::kRdfLangString, tag};
}

/// Writes the sample answer used by several tests: three variables, four rows.
std::string sample(Format format) {
  std::string out;
  auto w = makeWriter(format, out);
  w->begin({"s", "o", "n"});
  w->row({iri("http://example.org/a"), lit("plain"), lit("42", vocab::kXsdInteger)});
  w->row({bnode("b0"), lang("chat", "fr"), std::nullopt});
  w->row({std::nullopt, std::nullopt, std::nullopt});
  w->row({iri("http://example.org/b"), lit("x,\"y\"\n", "http://example.org/dt"),
          lit("1.5E3", vocab::kXsdDouble)});
  w->end();
  return out;
}

TEST(JsonWriter, SelectDocument) {
  std::string expected =
      R"({"head":{"vars":["s","o","n"]},"results":{"bindings":[)"
      "\n"
      R"({"s":{"type":"uri","value":"http://example.org/a"},"o":{"type":"literal","value":"plain"},)"
      R"("n":{"type":"literal","value":"42","datatype":"http://www.w3.org/2001/XMLSchema#integer"}},)"
      "\n"
      R"({"s":{"type":"bnode","value":"b0"},"o":{"type":"literal","value":"chat","xml:lang":"fr"}},)"
      "\n{},\n"
      R"({"s":{"type":"uri","value":"http://example.org/b"},)"
      R"("o":{"type":"literal","value":"x,\"y\"\n","datatype":"http://example.org/dt"},)"
      R"("n":{"type":"literal","value":"1.5E3","datatype":"http://www.w3.org/2001/XMLSchema#double"}})"
      "\n]}}\n";
  EXPECT_EQ(sample(Format::Json), expected);
  EXPECT_TRUE(nlohmann::json::accept(expected));
}

TEST(JsonWriter, Ask) {
  std::string t, f;
  makeWriter(Format::Json, t)->boolean(true);
  makeWriter(Format::Json, f)->boolean(false);
  EXPECT_EQ(t, "{\"head\":{},\"boolean\":true}\n");
  EXPECT_EQ(f, "{\"head\":{},\"boolean\":false}\n");
}

TEST(JsonWriter, EmptyResultAndNoVariables) {
  std::string out;
  auto w = makeWriter(Format::Json, out);
  w->begin(std::span<const std::string_view>());
  w->row(std::span<const std::optional<TermView>>());
  w->end();
  EXPECT_EQ(out, "{\"head\":{\"vars\":[]},\"results\":{\"bindings\":[\n{}\n]}}\n");
}

TEST(JsonEscaping, ControlCharactersQuotesAndUnicode) {
  std::string out;
  escape::appendJsonString(out, "a\"b\\c/\b\f\n\r\t\x01\x1f\x7f");
  EXPECT_EQ(out, "a\\\"b\\\\c/\\b\\f\\n\\r\\t\\u0001\\u001F\x7f");
  out.clear();
  escape::appendJsonString(out, std::string_view("\0x", 2));
  EXPECT_EQ(out, "\\u0000x");
  out.clear();
  // Multi-byte UTF-8 passes through; U+2028/U+2029 are escaped for JavaScript consumers.
  escape::appendJsonString(out, "é€😀\u2028\u2029");
  EXPECT_EQ(out, "é€😀\\u2028\\u2029");
}

TEST(JsonEscaping, IllFormedUtf8BecomesReplacementCharacter) {
  const std::string r = "\xEF\xBF\xBD";
  struct Case {
    std::string in, out;
  };
  for (const Case& c : std::vector<Case>{
           {"\x80", r},                          // lone continuation byte
           {"a\xC3", "a" + r},                   // truncated 2-byte sequence
           {"\xC0\xAF", r + r},                  // overlong '/'
           {"\xED\xA0\x80", r + r + r},          // UTF-8-encoded lone surrogate U+D800
           {"\xED\xBF\xBF", r + r + r},          // U+DFFF
           {"\xF4\x90\x80\x80", r + r + r + r},  // past U+10FFFF
           {"\xE2\x82", r + r},                  // truncated 3-byte sequence
           {"\xFF", r},
       }) {
    std::string out;
    escape::appendJsonString(out, c.in);
    EXPECT_EQ(out, c.out);
    // Whatever the input, the output is a valid JSON string.
    EXPECT_TRUE(nlohmann::json::accept("\"" + out + "\""));
  }
}

TEST(JsonEscaping, EveryByteGivesValidJson) {
  for (int b = 0; b < 256; ++b) {
    std::string in = "x" + std::string(1, static_cast<char>(b)) + "y";
    std::string out;
    escape::appendJsonString(out, in);
    auto parsed = nlohmann::json::parse("\"" + out + "\"");
    if (b < 0x80) {
      EXPECT_EQ(parsed.get<std::string>(), in) << b;
    }
  }
}

TEST(JsonWriter, EscapesVariableNamesAndIris) {
  std::string out;
  auto w = makeWriter(Format::Json, out);
  w->begin({"v"});
  w->row({iri("http://ex/\"q\"")});
  w->end();
  auto j = nlohmann::json::parse(out);
  EXPECT_EQ(j["results"]["bindings"][0]["v"]["value"], "http://ex/\"q\"");
}

TEST(XmlWriter, SelectDocument) {
  std::string expected =
      "<?xml version=\"1.0\"?>\n"
      "<sparql xmlns=\"http://www.w3.org/2005/sparql-results#\">\n"
      "<head>\n"
      "  <variable name=\"s\"/>\n"
      "  <variable name=\"o\"/>\n"
      "  <variable name=\"n\"/>\n"
      "</head>\n"
      "<results>\n"
      "<result><binding name=\"s\"><uri>http://example.org/a</uri></binding>"
      "<binding name=\"o\"><literal>plain</literal></binding>"
      "<binding name=\"n\"><literal datatype=\"http://www.w3.org/2001/XMLSchema#integer\">42"
      "</literal></binding></result>\n"
      "<result><binding name=\"s\"><bnode>b0</bnode></binding>"
      "<binding name=\"o\"><literal xml:lang=\"fr\">chat</literal></binding></result>\n"
      "<result></result>\n"
      "<result><binding name=\"s\"><uri>http://example.org/b</uri></binding>"
      "<binding name=\"o\"><literal datatype=\"http://example.org/dt\">x,\"y\"\n</literal>"
      "</binding><binding name=\"n\"><literal "
      "datatype=\"http://www.w3.org/2001/XMLSchema#double\">1.5E3</literal></binding>"
      "</result>\n"
      "</results>\n"
      "</sparql>\n";
  EXPECT_EQ(sample(Format::Xml), expected);
}

TEST(XmlWriter, Ask) {
  std::string out;
  makeWriter(Format::Xml, out)->boolean(true);
  EXPECT_EQ(out,
            "<?xml version=\"1.0\"?>\n<sparql xmlns=\"http://www.w3.org/2005/sparql-results#\">\n"
            "<head/>\n<boolean>true</boolean>\n</sparql>\n");
}

TEST(XmlEscaping, TextAndAttributes) {
  std::string out;
  escape::appendXmlText(out, "a<b>&c\"d'\r\n\te");
  EXPECT_EQ(out, "a&lt;b&gt;&amp;c\"d'&#13;\n\te");
  out.clear();
  escape::appendXmlAttribute(out, "a<b>&c\"d'\r\n\te");
  EXPECT_EQ(out, "a&lt;b&gt;&amp;c&quot;d'&#13;&#10;&#9;e");
  out.clear();
  // C0 controls XML 1.0 cannot carry, U+FFFE/U+FFFF and ill-formed UTF-8 become U+FFFD.
  escape::appendXmlText(out, "\x01\x0b|\xEF\xBF\xBE|\xC3|é");
  EXPECT_EQ(out, "\xEF\xBF\xBD\xEF\xBF\xBD|\xEF\xBF\xBD|\xEF\xBF\xBD|é");
  out.clear();
  escape::appendXmlText(out, "]]>");
  EXPECT_EQ(out, "]]&gt;");
}

TEST(CsvWriter, SelectDocument) {
  EXPECT_EQ(sample(Format::Csv),
            "s,o,n\r\n"
            "http://example.org/a,plain,42\r\n"
            "_:b0,chat,\r\n"
            ",,\r\n"
            "http://example.org/b,\"x,\"\"y\"\"\n\",1.5E3\r\n");
}

TEST(CsvWriter, QuotingRules) {
  std::string out;
  auto w = makeWriter(Format::Csv, out);
  w->begin({"a", "b", "c", "d", "e"});
  w->row({lit("has,comma"), lit("has\"quote"), lit("cr\rlf"), lit(""), lit(" spaced ")});
  w->end();
  EXPECT_EQ(out, "a,b,c,d,e\r\n\"has,comma\",\"has\"\"quote\",\"cr\rlf\",\"\", spaced \r\n");
}

TEST(CsvWriter, Ask) {
  std::string out;
  makeWriter(Format::Csv, out)->boolean(false);
  EXPECT_EQ(out, "_askResult\r\nfalse\r\n");
}

TEST(TsvWriter, SelectDocument) {
  EXPECT_EQ(sample(Format::Tsv),
            "?s\t?o\t?n\n"
            "<http://example.org/a>\t\"plain\"\t42\n"
            "_:b0\t\"chat\"@fr\t\n"
            "\t\t\n"
            "<http://example.org/b>\t\"x,\\\"y\\\"\\n\"^^<http://example.org/dt>\t1.5E3\n");
}

TEST(TsvWriter, NumbersAbbreviatedOnlyWhenTurtleAllows) {
  struct Case {
    std::string_view lexical, datatype, tsv;
  };
  for (const Case& c : std::vector<Case>{
           {"42", vocab::kXsdInteger, "42"},
           {"-01", vocab::kXsdInteger, "-01"},  // lexical form kept, never rewritten
           {"+7", vocab::kXsdInteger, "+7"},
           {"4.", vocab::kXsdDecimal, "\"4.\"^^<http://www.w3.org/2001/XMLSchema#decimal>"},
           {"4.0", vocab::kXsdDecimal, "4.0"},
           {".5", vocab::kXsdDecimal, ".5"},
           {"5", vocab::kXsdDecimal, "\"5\"^^<http://www.w3.org/2001/XMLSchema#decimal>"},
           {"1.0e6", vocab::kXsdDouble, "1.0e6"},
           {"1E0", vocab::kXsdDouble, "1E0"},
           {"1.5", vocab::kXsdDouble, "\"1.5\"^^<http://www.w3.org/2001/XMLSchema#double>"},
           {"INF", vocab::kXsdDouble, "\"INF\"^^<http://www.w3.org/2001/XMLSchema#double>"},
           {"12", "http://www.w3.org/2001/XMLSchema#int",
            "\"12\"^^<http://www.w3.org/2001/XMLSchema#int>"},
           {"true", vocab::kXsdBoolean, "\"true\"^^<http://www.w3.org/2001/XMLSchema#boolean>"},
           {" 1", vocab::kXsdInteger, "\" 1\"^^<http://www.w3.org/2001/XMLSchema#integer>"},
       }) {
    std::string out;
    escape::appendTsvTerm(out, lit(c.lexical, c.datatype));
    EXPECT_EQ(out, c.tsv) << c.lexical;
  }
}

TEST(TsvWriter, EscapesTabsNewlinesAndIris) {
  std::string out;
  escape::appendTsvTerm(out, lit("a\tb\nc\rd\\e\"f"));
  EXPECT_EQ(out, "\"a\\tb\\nc\\rd\\\\e\\\"f\"");
  out.clear();
  escape::appendTsvTerm(out, iri("http://ex/a b>"));
  EXPECT_EQ(out, "<http://ex/a\\u0020b\\u003E>");
  out.clear();
  escape::appendTsvTerm(out, lang("x", "en-GB"));
  EXPECT_EQ(out, "\"x\"@en-GB");
}

TEST(TsvWriter, TermsMatchNTriplesExceptNumbers) {
  // Every byte in a literal, an IRI and a datatype IRI: the TSV form is N-Triples.
  for (int b = 0; b < 256; ++b) {
    std::string s = "a" + std::string(1, static_cast<char>(b)) + "z";
    std::string ex = "http://ex/" + s;
    for (TermView t : {lit(s), lit(s, ex), lang(s, "en"), iri(ex)}) {
      std::string tsv, nt;
      escape::appendTsvTerm(tsv, t);
      storage::appendNTriples(nt, t);
      EXPECT_EQ(tsv, nt) << b;
    }
  }
}

TEST(TsvWriter, Ask) {
  std::string out;
  makeWriter(Format::Tsv, out)->boolean(true);
  EXPECT_EQ(out, "?_askResult\ntrue\n");
}

TEST(ResultsWriter, MisuseThrows) {
  std::string out;
  auto w = makeWriter(Format::Json, out);
  EXPECT_THROW(w->row({iri("x")}), std::logic_error);
  EXPECT_THROW(w->end(), std::logic_error);
  w->begin({"a", "b"});
  EXPECT_THROW(w->row({iri("x")}), std::logic_error);
  EXPECT_THROW(w->begin({"a"}), std::logic_error);
  EXPECT_THROW(w->boolean(true), std::logic_error);
  w->end();
  EXPECT_THROW(w->row({iri("x"), iri("y")}), std::logic_error);
  EXPECT_THROW(w->end(), std::logic_error);
}

TEST(ResultsWriter, FactoryByNameAndMediaType) {
  std::vector<std::string> chunks;
  auto sink = [&](std::string_view c) { chunks.emplace_back(c); };
  for (std::string_view name :
       {"json", "xml", "csv", "tsv", "text/csv", "application/sparql-results+xml; charset=utf-8"}) {
    auto w = makeWriter(name, sink);
    ASSERT_NE(w, nullptr) << name;
    EXPECT_EQ(w->format(), *parseFormat(name));
    EXPECT_EQ(w->mediaType(), mediaType(w->format()));
  }
  EXPECT_EQ(makeWriter("table", sink), nullptr);
  EXPECT_EQ(makeWriter("text/html", sink), nullptr);
}

TEST(ResultsWriter, StreamsChunksBeforeTheEnd) {
  for (Format f : {Format::Json, Format::Xml, Format::Csv, Format::Tsv}) {
    std::string streamed;
    int chunks = 0;
    auto w = makeWriter(
        f,
        [&](std::string_view c) {
          EXPECT_FALSE(c.empty());
          streamed += c;
          ++chunks;
        },
        WriterOptions{256});
    w->begin({"x", "y"});
    int chunksBeforeEnd = -1;
    for (int i = 0; i < 100; ++i) {
      std::string label = "n" + std::to_string(i);
      w->row({iri("http://example.org/thing"), lit(label)});
      if (i == 20) chunksBeforeEnd = chunks;
    }
    EXPECT_GT(chunksBeforeEnd, 0) << shortName(f) << ": nothing left before the end";
    w->end();
    // The chunks make up exactly the document a string target gets.
    std::string whole;
    auto w2 = makeWriter(f, whole);
    w2->begin({"x", "y"});
    for (int i = 0; i < 100; ++i) {
      std::string label = "n" + std::to_string(i);
      w2->row({iri("http://example.org/thing"), lit(label)});
    }
    w2->end();
    EXPECT_EQ(streamed, whole) << shortName(f);
    EXPECT_EQ(w->bytesWritten(), whole.size());
    EXPECT_EQ(w2->bytesWritten(), whole.size());
    EXPECT_EQ(w->rowCount(), 100u);
  }
}

TEST(ResultsWriter, ExplicitFlushHandsOverBufferedRows) {
  std::string streamed;
  auto w = makeWriter(Format::Tsv, [&](std::string_view c) { streamed += c; });
  w->begin({"x"});
  w->row({lit("1", vocab::kXsdInteger)});
  EXPECT_EQ(streamed, "");  // below the threshold: still buffered
  w->flush();
  EXPECT_EQ(streamed, "?x\n1\n");
  w->end();
  EXPECT_EQ(streamed, "?x\n1\n");
}

TEST(ResultsWriter, StringTargetIsAppendedTo) {
  std::string out = "prefix:";
  auto w = makeWriter(Format::Csv, out);
  w->begin({"x"});
  w->end();
  EXPECT_EQ(out, "prefix:x\r\n");
  EXPECT_EQ(w->bytesWritten(), 3u);
}

TEST(ResultsWriter, RowsMakeNoHeapAllocations) {
  if (!RKG_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  for (Format f : {Format::Json, Format::Xml, Format::Csv, Format::Tsv}) {
    std::size_t total = 0;
    auto w = makeWriter(
        f, [&](std::string_view c) { total += c.size(); }, WriterOptions{4096});
    w->begin({"s", "p", "o", "missing"});
    std::array<std::optional<TermView>, 4> row = {
        iri("http://example.org/robot/arm1"), iri("http://example.org/p#state"),
        lang("en \"mouvement\" \u00e9\n<&>", "fr-CA"), std::nullopt};
    std::array<std::optional<TermView>, 4> row2 = {bnode("b12"), iri("http://example.org/p#at"),
                                                   lit("2024-01-01T00:00:00Z", vocab::kXsdDateTime),
                                                   lit("3.25", vocab::kXsdDecimal)};
    // Warm up: the buffer reaches its working size.
    for (int i = 0; i < 500; ++i) {
      w->row(row);
      w->row(row2);
    }
    long before = rkg::test::allocationCount();
    for (int i = 0; i < 5000; ++i) {
      w->row(row);
      w->row(row2);
    }
    long after = rkg::test::allocationCount();
    EXPECT_EQ(after - before, 0) << shortName(f);
    w->end();
    EXPECT_GT(total, 0u);
  }
}

}  // namespace
}  // namespace rkg::query::results
