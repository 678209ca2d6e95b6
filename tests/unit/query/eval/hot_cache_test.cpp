// SPDX-License-Identifier: MIT
// Queries over the store's in-memory arrays (hot-range cache) answer exactly as over SQLite,
// and a write between two queries changes the answer while older snapshots keep theirs.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>

#include "query/engine.h"
#include "query/results/compare.h"
#include "storage/bulk_loader.h"
#include "tests/unit/storage/test_util.h"

namespace rkg::query::testing {
namespace {

// A small robot history: tick events of a class hierarchy with statuses and timestamps, one
// named graph per task, plus the schema in the default graph.
std::string history() {
  std::string t =
      "@prefix : <http://ex/> .\n"
      "@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .\n"
      "@prefix xsd: <http://www.w3.org/2001/XMLSchema#> .\n"
      ":Action rdfs:subClassOf :Node . :Constraint rdfs:subClassOf :Action .\n"
      ":P2P rdfs:subClassOf :Constraint . :Seq rdfs:subClassOf :Node .\n";
  const char* classes[] = {":Action", ":Constraint", ":P2P", ":Seq"};
  const char* statuses[] = {":Success", ":Failure", ":Running"};
  for (int task = 0; task < 6; ++task) {
    t += ":g" + std::to_string(task) + " {\n";
    for (int i = 0; i < 60; ++i) {
      const int n = task * 60 + i;
      const std::string e = ":e" + std::to_string(n);
      char ts[64];
      std::snprintf(ts, sizeof ts, "\"2024-03-01T08:%02d:%02dZ\"^^xsd:dateTime", n / 60 % 60,
                    n % 60);
      t += e + " a " + classes[n % 4] + " ; :status " + statuses[(n * 7) % 3] + " ; :at " + ts;
      if (i > 0) t += " ; :next :e" + std::to_string(n - 1);
      t += " .\n";
    }
    t += "}\n";
  }
  return t;
}

const char* kQueries[] = {
    // Status histogram over a subclass closure (probes of the status array per event).
    "PREFIX : <http://ex/> PREFIX rdfs: <http://www.w3.org/2000/01/rdf-schema#>\n"
    "SELECT ?s (COUNT(?e) AS ?n) WHERE { ?c rdfs:subClassOf* :Action . ?e a ?c ; :status ?s }\n"
    "GROUP BY ?s ORDER BY ?s",
    // A chain join and a range filter on inline dateTimes.
    "PREFIX : <http://ex/> PREFIX xsd: <http://www.w3.org/2001/XMLSchema#>\n"
    "SELECT ?e ?f ?t WHERE { ?e :next ?f ; :at ?t . ?f :status :Failure .\n"
    "  FILTER(?t >= \"2024-03-01T08:03:00Z\"^^xsd:dateTime) } ORDER BY ?e",
    // Every quad of a predicate, with its graph.
    "PREFIX : <http://ex/> SELECT ?g ?e ?s WHERE { GRAPH ?g { ?e :status ?s } } ORDER BY ?e",
    // Optional and counts per class.
    "PREFIX : <http://ex/> SELECT ?c (COUNT(*) AS ?n) (COUNT(?f) AS ?m) WHERE {\n"
    "  ?e a ?c OPTIONAL { ?f :next ?e } } GROUP BY ?c ORDER BY ?c",
    // Lookup by object.
    "PREFIX : <http://ex/> SELECT ?e WHERE { ?e :status :Running ; a :P2P } ORDER BY ?e",
};

std::unique_ptr<storage::QuadStore> openStore(const std::string& path, bool hot) {
  storage::StoreOptions o;
  if (hot)
    o.hotCacheMinDemand = 1;  // build arrays as soon as a predicate is scanned
  else
    o.hotCacheBytes = 0;
  auto store = std::make_unique<storage::QuadStore>(path, o);
  auto txn = store->write();
  storage::BulkLoader loader(txn);
  storage::LoadOptions lo;
  lo.syntax = storage::RdfSyntax::TriG;
  lo.baseIri = "http://ex/";
  loader.loadString(history(), lo);
  loader.finish();
  txn.commit();
  return store;
}

results::QueryResult run(const QueryEngine& engine, const storage::Snapshot& snap,
                         const std::string& q) {
  QueryOptions opts;
  opts.unionDefaultGraph = true;
  CollectingSink sink;
  engine.execute(snap, q, opts, sink);
  return sink.result();
}

void expectSame(const results::QueryResult& a, const results::QueryResult& b, bool ordered,
                const std::string& what) {
  std::string why;
  EXPECT_TRUE(
      results::equivalent(a, b, results::CompareOptions{ordered, false, false, 1000000}, &why))
      << what << ": " << why;
}

TEST(HotCacheQueries, AnswersEqualThoseOverSqlite) {
  storage::testing::TempDb a, b;
  auto hot = openStore(a.path(), true);
  auto cold = openStore(b.path(), false);
  QueryEngine engine;
  for (int round = 0; round < 3; ++round) {
    for (const char* q : kQueries) {
      auto rh = hot->read();
      auto rc = cold->read();
      results::QueryResult want = run(engine, rc, q);
      EXPECT_GE(want.table.rows.size(), 3u) << q;
      expectSame(run(engine, rh, q), want, true,
                 std::string(q) + " round " + std::to_string(round));
    }
  }
  EXPECT_GE(hot->hotCacheStats().runs, 4u);  // the queries ran over in-memory arrays
  EXPECT_EQ(cold->hotCacheStats().runs, 0u);
}

TEST(HotCacheQueries, AWriteBetweenQueriesChangesTheAnswerOldSnapshotsKeepTheirs) {
  storage::testing::TempDb db;
  auto store = openStore(db.path(), true);
  QueryEngine engine;
  const std::string q =
      "PREFIX : <http://ex/> SELECT (COUNT(?e) AS ?n) WHERE { ?e :status :Failure ; a :P2P }";
  auto count = [&](const storage::Snapshot& s) {
    auto r = run(engine, s, q);
    EXPECT_EQ(r.table.rows.size(), 1u);
    return r.table.rows.empty() || !r.table.rows[0][0] ? std::string("-1")
                                                       : r.table.rows[0][0]->value;
  };
  std::string before;
  for (int i = 0; i < 3; ++i) before = count(store->read());  // arrays built and used
  ASSERT_GE(store->hotCacheStats().runs, 1u);
  auto old = store->read();
  {
    auto w = store->write();
    storage::TermId e = w.intern(storage::Term::iri("http://ex/new"));
    w.insert({e, w.intern(storage::Term::iri("http://ex/status")),
              w.intern(storage::Term::iri("http://ex/Failure")), storage::kDefaultGraph});
    w.insert({e, w.intern(storage::Term::iri("http://www.w3.org/1999/02/22-rdf-syntax-ns#type")),
              w.intern(storage::Term::iri("http://ex/P2P")), storage::kDefaultGraph});
    w.commit();
  }
  const std::string after = count(store->read());
  EXPECT_EQ(std::stoi(after), std::stoi(before) + 1);
  EXPECT_EQ(count(store->read()), after);  // again, over the new version's arrays
  EXPECT_EQ(count(old), before);           // the snapshot from before the write
}

}  // namespace
}  // namespace rkg::query::testing
