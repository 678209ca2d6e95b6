// SPDX-License-Identifier: MIT
// The nesting limit of Turtle and TriG input: deep [ ], ( ) and { } are refused before serd
// recurses into them, through every entry point; brackets in strings, IRIs and comments are
// data.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "storage/bulk_loader.h"
#include "storage/quad_store.h"
#include "storage/rdf_syntax.h"
#include "test_util.h"

using namespace rkg::storage;
using rkg::storage::testing::TempDb;

namespace {

/// `<s> <p> [ <p> [ <p> ... <o> ] ] .` with `depth` nested blank nodes.
std::string nestedBlankNodes(int depth) {
  std::string doc = "<http://e/s> <http://e/p> ";
  for (int i = 0; i < depth; ++i) doc += "[ <http://e/p> ";
  doc += "<http://e/o>";
  for (int i = 0; i < depth; ++i) doc += " ]";
  return doc + " .\n";
}

/// `<s> <p> ((( ... <o> ))) .` with `depth` nested collections.
std::string nestedCollections(int depth) {
  return "<http://e/s> <http://e/p> " + std::string(static_cast<std::size_t>(depth), '(') +
         " <http://e/o> " + std::string(static_cast<std::size_t>(depth), ')') + " .\n";
}

std::uint64_t parse(std::string_view text, RdfSyntax syntax,
                    unsigned maxDepth = kDefaultMaxNestingDepth) {
  ParseOptions options{syntax, "http://e/", ""};
  options.maxNestingDepth = maxDepth;
  return parseString(text, options,
                     [](const TermView&, const TermView&, const TermView&, const TermView&) {});
}

/// The SyntaxError that `f` throws (fails the test when it throws none).
template <class F>
SyntaxError errorOf(F f) {
  try {
    f();
  } catch (const SyntaxError& e) {
    return e;
  }
  ADD_FAILURE() << "no SyntaxError";
  return SyntaxError("", 0, 0);
}

bool namesTheLimit(const SyntaxError& e, unsigned limit) {
  return std::string(e.what()).find("max-nesting-depth (" + std::to_string(limit) + ")") !=
         std::string::npos;
}

class TempFile {
 public:
  explicit TempFile(const std::string& text, const char* ext = ".ttl")
      : path_((std::filesystem::temp_directory_path() /
               ("rkg-nesting-" + std::to_string(::getpid()) + "-" + std::to_string(n_++) + ext))
                  .string()) {
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  ~TempFile() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  static inline int n_ = 0;
  std::string path_;
};

}  // namespace

TEST(Nesting, ThirtyThousandBlankNodesAreRefusedWithTheLimitAndWhere) {
  const std::string doc = nestedBlankNodes(30000);
  SyntaxError e = errorOf([&] { parse(doc, RdfSyntax::Turtle); });
  EXPECT_TRUE(namesTheLimit(e, 1000)) << e.what();
  EXPECT_EQ(e.line, 1u);
  // The 1001st '[': after "<http://e/s> <http://e/p> " (26 characters) and 1000 "[ <http://e/p> ".
  EXPECT_EQ(e.column, 26u + 1000u * 15u + 1u);
}

TEST(Nesting, ThirtyThousandCollectionsAreRefused) {
  SyntaxError e = errorOf([&] { parse(nestedCollections(30000), RdfSyntax::Turtle); });
  EXPECT_TRUE(namesTheLimit(e, 1000)) << e.what();
  e = errorOf([&] { parse(nestedCollections(30000), RdfSyntax::TriG); });
  EXPECT_TRUE(namesTheLimit(e, 1000)) << e.what();
}

TEST(Nesting, DeepTrigGraphBracesAreRefused) {
  const std::string doc = "<http://e/g> " + std::string(30000, '{');
  SyntaxError e = errorOf([&] { parse(doc, RdfSyntax::TriG); });
  EXPECT_TRUE(namesTheLimit(e, 1000)) << e.what();
}

TEST(Nesting, AHundredLevelsParse) {
  // Each blank node is the object of one triple and the subject of the next.
  EXPECT_EQ(parse(nestedBlankNodes(100), RdfSyntax::Turtle), 101u);
  // A collection of one element: rdf:first and rdf:rest per level, and the triple itself.
  EXPECT_EQ(parse(nestedCollections(100), RdfSyntax::TriG), 201u);
}

TEST(Nesting, TheLimitIsConfigurable) {
  const std::string doc = nestedBlankNodes(5);
  EXPECT_EQ(parse(doc, RdfSyntax::Turtle, 5), 6u);
  SyntaxError e = errorOf([&] { parse(doc, RdfSyntax::Turtle, 4); });
  EXPECT_TRUE(namesTheLimit(e, 4)) << e.what();
  // Without a limit given, the default's.
  e = errorOf([&] { parse(nestedBlankNodes(5000), RdfSyntax::Turtle); });
  EXPECT_TRUE(namesTheLimit(e, kDefaultMaxNestingDepth));
}

TEST(Nesting, BracketsInStringsIrisCommentsAndEscapesAreNotCounted) {
  const std::string brackets = "[[[[(((({{{{";
  const std::string doc =
      "@prefix ex: <http://e/> .\n"
      "# a comment [[[[ ((((\n"
      "ex:s ex:p \"" +
      brackets + "\" , '" + brackets +
      "' ,\n"
      "  \"\"\"long \"\" \" " +
      brackets + "\n" + brackets +
      "\"\"\" ,\n"
      "  '''long '' ' " +
      brackets +
      "''' ,\n"
      "  \"escaped \\\" " +
      brackets + "\" , 'escaped \\' " + brackets +
      "' ,\n"
      "  \"\" , '' ,\n"  // empty strings end at once
      "  <http://e/" +
      brackets.substr(0, 8) +
      "> ,\n"
      "  ex:local\\(\\(\\(\\( ,\n"
      "  [ ex:q ( ex:o ) ] .  # [[[[\n";
  // Only "[ ex:q ( ex:o ) ]" nests: 2 levels. 11 objects of ex:s, ex:q, rdf:first, rdf:rest.
  EXPECT_EQ(parse(doc, RdfSyntax::Turtle, 2), 14u);
  EXPECT_THROW(parse(doc, RdfSyntax::Turtle, 1), SyntaxError);
}

TEST(Nesting, AShortStringEndsAtALineBreakForTheCount) {
  // serd refuses a line break in a short string; the brackets after it count.
  const std::string doc = "<http://e/s> <http://e/p> \"open\n" + std::string(50, '[');
  SyntaxError e = errorOf([&] { parse(doc, RdfSyntax::Turtle, 10); });
  EXPECT_TRUE(namesTheLimit(e, 10)) << e.what();
  EXPECT_EQ(e.line, 2u);
  EXPECT_EQ(e.column, 11u);
}

TEST(Nesting, FilesAreScannedAcrossReadBoundaries) {
  // A long string of brackets across serd's 4 KiB reads, then real nesting past the limit.
  const std::string quiet =
      "<http://e/s> <http://e/p> \"\"\"" + std::string(20000, '[') + "\"\"\" .\n";
  TempFile ok(quiet);
  std::uint64_t n =
      parseFile(ok.path(), ParseOptions{RdfSyntax::Turtle, "", ""},
                [](const TermView&, const TermView&, const TermView&, const TermView&) {});
  EXPECT_EQ(n, 1u);
  TempFile deep(quiet + nestedBlankNodes(30000));
  SyntaxError e = errorOf([&] {
    parseFile(deep.path(), ParseOptions{RdfSyntax::Turtle, "", ""},
              [](const TermView&, const TermView&, const TermView&, const TermView&) {});
  });
  EXPECT_TRUE(namesTheLimit(e, 1000)) << e.what();
  EXPECT_EQ(e.line, 2u);
}

TEST(Nesting, TheBulkLoaderRefusesDeepInputAndLoadsNothing) {
  TempDb db;
  QuadStore store(db.path());
  TempFile deep(nestedCollections(30000), ".trig");
  {
    auto txn = store.write();
    BulkLoader loader(txn);
    SyntaxError e = errorOf([&] { loader.load(deep.path(), LoadOptions{}); });
    EXPECT_TRUE(namesTheLimit(e, 1000)) << e.what();
  }
  {
    auto txn = store.write();
    BulkLoader loader(txn);
    LoadOptions options;
    options.syntax = RdfSyntax::Turtle;
    SyntaxError e = errorOf([&] { loader.loadString(nestedBlankNodes(30000), options); });
    EXPECT_TRUE(namesTheLimit(e, 1000)) << e.what();
  }
  EXPECT_EQ(store.read().count(QuadPattern{}), 0u);
}
