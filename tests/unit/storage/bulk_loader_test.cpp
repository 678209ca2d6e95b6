// SPDX-License-Identifier: MIT
// Bulk loading: all-or-nothing documents, graph override, blank-node scoping, statistics.
#include "storage/bulk_loader.h"

#include <gtest/gtest.h>

#include "test_util.h"

using namespace rkg::storage;
using rkg::storage::testing::allQuads;
using rkg::storage::testing::parseQuads;
using rkg::storage::testing::TempDb;

namespace {

constexpr const char* kDoc = R"(@prefix ex: <http://example.org/> .
ex:g1 { ex:s ex:p "a" , 5 , "2024-03-01T08:00:00Z"^^<http://www.w3.org/2001/XMLSchema#dateTime> .
        _:b ex:p ex:s . }
ex:s ex:q ex:o .
ex:s ex:q ex:o .
)";

LoadResult loadText(QuadStore& store, std::string_view text, LoadOptions lo = {}) {
  if (!lo.syntax) lo.syntax = RdfSyntax::TriG;
  WriteTxn w = store.write();
  BulkLoader loader(w);
  loader.loadString(text, lo);
  LoadResult r = loader.finish();
  w.commit();
  return r;
}

}  // namespace

TEST(BulkLoader, LoadsADocumentIntoAnEmptyStore) {
  TempDb db;
  QuadStore store(db.path());
  LoadResult r = loadText(store, kDoc);
  EXPECT_EQ(r.statements, 6u);
  EXPECT_EQ(r.added, 5u);  // the duplicate triple counts once
  ReadTxn t = store.read();
  std::string why;
  EXPECT_TRUE(isomorphic(allQuads(t), parseQuads(kDoc), &why)) << why;
  auto st = t.stats();
  EXPECT_EQ(st.quads, 5u);
  EXPECT_EQ(st.namedGraphs, 1u);
  ASSERT_FALSE(st.predicates.empty());
  EXPECT_EQ(st.predicates[0].quads, 4u);  // ex:p
  EXPECT_EQ(st.predicates[0].subjects, 2u);
  // The secondary indexes were rebuilt: an object-bound scan works.
  QuadPattern pat;
  pat.o = *t.lookup(Term::iri("http://example.org/o"));
  EXPECT_EQ(t.count(pat), 1u);
}

TEST(BulkLoader, SecondLoadMergesAndScopesBlankNodes) {
  TempDb db;
  QuadStore store(db.path());
  loadText(store, kDoc);
  LoadResult r = loadText(store, kDoc);
  EXPECT_EQ(r.added, 1u);  // only the new blank node's quad is new
  EXPECT_EQ(store.read().count({}), 6u);
}

TEST(BulkLoader, BadDocumentLoadsNothing) {
  TempDb db;
  QuadStore store(db.path());
  loadText(store, "<http://a> <http://b> <http://c> .", {RdfSyntax::Turtle, {}, {}, {}});
  {
    WriteTxn w = store.write();
    BulkLoader loader(w);
    std::string bad = "<http://x> <http://y> <http://z> .\n";
    for (int i = 0; i < 1000; ++i) bad += "<http://x" + std::to_string(i) + "> <http://y> 1 .\n";
    bad += "<http://x> <http://y> .\n";
    LoadOptions lo;
    lo.syntax = RdfSyntax::Turtle;
    EXPECT_THROW(loader.loadString(bad, lo), SyntaxError);
    // the caller rolls back by dropping the transaction
  }
  ReadTxn t = store.read();
  EXPECT_EQ(t.count({}), 1u);
  EXPECT_FALSE(t.lookup(Term::iri("http://x")));
}

TEST(BulkLoader, GraphOptionOverridesTheDocument) {
  TempDb db;
  QuadStore store(db.path());
  LoadOptions lo;
  lo.graph = Term::iri("http://example.org/into");
  loadText(store, kDoc, lo);
  ReadTxn t = store.read();
  TermId g = *t.lookup(Term::iri("http://example.org/into"));
  EXPECT_EQ(t.namedGraphs(), std::vector<TermId>{g});
  QuadPattern pat;
  pat.g = g;
  EXPECT_EQ(t.count(pat), 5u);
}
