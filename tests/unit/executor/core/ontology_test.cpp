// SPDX-License-Identifier: MIT
// The schema graph: loaded from ontology/ idempotently, replaced when the files change,
// namespaces rewritten, invalid files rejected before writing, and SPARQL over the union of
// the schema and a task's history finds the tick events through rdfs:subClassOf*.
#include "executor/ontology.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <set>
#include <string>

#include "core_test_support.h"
#include "query/engine.h"

namespace rkg::executor::testing {
namespace {

namespace fs = std::filesystem;
using storage::Term;

const std::string kSource = RKG_SOURCE_DIR;

OntologyOptions sourceOptions() {
  OntologyOptions o;
  o.directory = kSource + "/ontology";
  return o;
}

/// A copy of ontology/ that a test may edit.
class OntologyCopy {
 public:
  OntologyCopy() {
    static int n = 0;
    dir_ = fs::temp_directory_path() /
           ("rkg_ontology_" + std::to_string(::getpid()) + "_" + std::to_string(++n));
    fs::create_directories(dir_);
    for (const char* f : {"sem.ttl", "kgs.ttl", "prefixes.ttl"})
      fs::copy_file(kSource + "/ontology/" + f, dir_ / f);
  }
  ~OntologyCopy() { fs::remove_all(dir_); }
  void append(const std::string& file, const std::string& text) {
    std::ofstream(dir_ / file, std::ios::app) << text;
  }
  OntologyOptions options() const {
    OntologyOptions o;
    o.directory = dir_.string();
    return o;
  }

 private:
  fs::path dir_;
};

bool holds(storage::QuadStore& store, const std::string& g, const std::string& s,
           const std::string& p, const std::string& o) {
  auto snap = store.read();
  auto gi = snap.lookup(Term::iri(g)), si = snap.lookup(Term::iri(s)),
       pi = snap.lookup(Term::iri(p)), oi = snap.lookup(Term::iri(o));
  if (!gi || !si || !pi || !oi) return false;
  return snap.count({.s = *si, .p = *pi, .o = *oi, .g = *gi}) == 1;
}

std::uint64_t graphSize(storage::QuadStore& store, const std::string& g) {
  auto snap = store.read();
  auto gi = snap.lookup(Term::iri(g));
  return gi ? snap.count({.g = *gi}) : 0;
}

const std::string kSubClassOf = task::Vocabulary::rdfs("subClassOf");

TEST(Ontology, LoadsIntoItsOwnGraphOnceAndWritesNothingTheSecondTime) {
  TempStore store;
  const OntologyLoad first = loadOntology(*store, sourceOptions());
  EXPECT_TRUE(first.written);
  EXPECT_EQ(first.graph, "https://w3id.org/rkg/graph/ontology");
  EXPECT_GT(first.triples, 300u);
  EXPECT_EQ(graphSize(*store, first.graph), first.triples);
  EXPECT_TRUE(
      holds(*store, first.graph, kVocab.kgs("Task"), kSubClassOf, task::Vocabulary::sem("Event")));
  EXPECT_TRUE(holds(*store, first.graph, kVocab.kgs("ActionNodeEvent"), kSubClassOf,
                    kVocab.kgs("BtreeNodeEvent")));
  EXPECT_EQ(pairs(*store, first.graph, kVocab.kgs("sourceDigest")),
            (std::set<std::pair<std::string, std::string>>{{first.graph, first.digest}}));

  const OntologyLoad second = loadOntology(*store, sourceOptions());
  EXPECT_FALSE(second.written);
  EXPECT_EQ(second.digest, first.digest);
  EXPECT_EQ(second.triples, first.triples);
}

TEST(Ontology, UnchangedFilesNeedNoWriteTransaction) {
  TempStore store;
  loadOntology(*store, sourceOptions());
  // While another writer holds the store, an unchanged load must not wait for it.
  auto blocker = store->write();
  auto again =
      std::async(std::launch::async, [&] { return loadOntology(*store, sourceOptions()); });
  EXPECT_EQ(again.wait_for(std::chrono::seconds(20)), std::future_status::ready);
  blocker.rollback();
  EXPECT_FALSE(again.get().written);
}

TEST(Ontology, ChangedFilesReplaceTheGraph) {
  TempStore store;
  OntologyCopy copy;
  const OntologyLoad before = loadOntology(*store, copy.options());
  copy.append("kgs.ttl",
              "\nkgs:ExtraEvent a owl:Class ; rdfs:subClassOf kgs:BtreeNodeEvent ;\n"
              "    rdfs:label \"extra\" ; rdfs:comment \"test\" .\n");
  const OntologyLoad after = loadOntology(*store, copy.options());
  EXPECT_TRUE(after.written);
  EXPECT_NE(after.digest, before.digest);
  EXPECT_EQ(after.triples, before.triples + 4);
  EXPECT_EQ(graphSize(*store, after.graph), after.triples);
  EXPECT_TRUE(holds(*store, after.graph, kVocab.kgs("ExtraEvent"), kSubClassOf,
                    kVocab.kgs("BtreeNodeEvent")));
  // One digest, the new one: the old content was replaced, not added to.
  EXPECT_EQ(pairs(*store, after.graph, kVocab.kgs("sourceDigest")),
            (std::set<std::pair<std::string, std::string>>{{after.graph, after.digest}}));
  EXPECT_FALSE(loadOntology(*store, copy.options()).written);
}

TEST(Ontology, InvalidFileIsRejectedAndTheOldGraphKept) {
  TempStore store;
  OntologyCopy copy;
  const OntologyLoad before = loadOntology(*store, copy.options());
  copy.append("sem.ttl", "\nsem:Broken a \n");
  try {
    loadOntology(*store, copy.options());
    FAIL() << "expected OntologyError";
  } catch (const OntologyError& e) {
    EXPECT_NE(std::string(e.what()).find("sem.ttl:"), std::string::npos) << e.what();
  }
  EXPECT_EQ(graphSize(*store, before.graph), before.triples);
  OntologyOptions missing = copy.options();
  missing.files.push_back("absent.ttl");
  EXPECT_THROW(loadOntology(*store, missing), OntologyError);
}

TEST(Ontology, ConfiguredNamespacesAreRewritten) {
  TempStore store;
  OntologyOptions options = sourceOptions();
  options.namespaces.kgs = "http://example.org/kgs#";
  options.namespaces.revt = "http://example.org/revt#";
  options.namespaces.graphs = "http://example.org/graph/";
  const OntologyLoad load = loadOntology(*store, options);
  EXPECT_EQ(load.graph, "http://example.org/graph/ontology");
  EXPECT_TRUE(holds(*store, load.graph, "http://example.org/kgs#Task", kSubClassOf,
                    task::Vocabulary::sem("Event")));
  EXPECT_TRUE(holds(*store, load.graph, "http://example.org/revt#Success",
                    task::Vocabulary::rdf("type"), "http://example.org/kgs#Status"));
  // No IRI of the default kgs/revt namespaces is left.
  auto snap = store->read();
  auto g = snap.lookup(Term::iri(load.graph));
  ASSERT_TRUE(g);
  auto cursor = snap.scan({.g = *g});
  for (storage::Quad q; cursor.next(q);) {
    for (storage::TermId id : {q.s, q.p, q.o}) {
      const Term t = snap.decode(id);
      EXPECT_FALSE(t.value.starts_with("https://w3id.org/rkg/kgs") ||
                   t.value.starts_with("https://w3id.org/rkg/revt"))
          << t.value;
    }
  }
}

std::uint64_t countAnswer(storage::QuadStore& store, const std::string& sparql, bool unionDefault) {
  query::QueryEngine engine;
  query::QueryOptions options;
  options.unionDefaultGraph = unionDefault;
  query::CollectingSink sink;
  auto snap = store.read();
  engine.execute(snap, sparql, options, sink);
  const auto& table = sink.result().table;
  EXPECT_EQ(table.rows.size(), 1u);
  if (table.rows.size() != 1 || !table.rows[0][0]) return 0;
  return std::stoull(table.rows[0][0]->value);
}

TEST(Ontology, SubClassOfStarFindsTheTickEventsOfATask) {
  Rig rig;
  loadOntology(*rig.store, sourceOptions());
  rig.service->submitJson(R"({"id": "onto", "actor": "robot_1", "tickRate": 1000, "tree":
      {"type": "Sequence", "name": "root", "children": [
        {"type": "Sim", "name": "a", "params": {"running": 2}},
        {"type": "Parallel", "name": "par", "children": [
          {"type": "Sim", "name": "b", "params": {"running": 1}},
          {"type": "Sim", "name": "c", "params": {"running": 0}}]}]}})");
  ASSERT_TRUE(rig.executor->runNext());
  const std::string history = rig.history("onto");
  const std::uint64_t instances = pairs(*rig.store, history, kVocab.kgs("hasStatus")).size();
  // Ticks 0-1: root, a; tick 2: root, a, par, b, c; tick 3: root, par, b.
  ASSERT_EQ(instances, 12u);

  const std::string prefixes =
      "PREFIX sem: <http://semanticweb.cs.vu.nl/2009/11/sem/>\n"
      "PREFIX rdfs: <http://www.w3.org/2000/01/rdf-schema#>\n"
      "PREFIX kgs: <https://w3id.org/rkg/kgs#>\n";
  // The union default graph: schema, task graph and history together.
  EXPECT_EQ(countAnswer(*rig.store,
                        prefixes + "SELECT (COUNT(DISTINCT ?e) AS ?n) WHERE {"
                                   " ?e a/rdfs:subClassOf* sem:Event ; kgs:hasStatus ?s }",
                        true),
            instances);
  // The same with an explicit data set.
  const std::string fromBoth = prefixes + "SELECT (COUNT(DISTINCT ?e) AS ?n) FROM <" + history +
                               "> FROM <" + ontologyGraph({}) +
                               "> WHERE { ?e a/rdfs:subClassOf* sem:Event }";
  EXPECT_EQ(countAnswer(*rig.store, fromBoth, false), instances);
  // Without the schema in the data set no instance is typed sem:Event.
  EXPECT_EQ(countAnswer(*rig.store,
                        prefixes + "SELECT (COUNT(DISTINCT ?e) AS ?n) FROM <" + history +
                            "> WHERE { ?e a/rdfs:subClassOf* sem:Event }",
                        false),
            0u);
  // The task itself is an event too (kgs:Task rdfs:subClassOf sem:Event).
  EXPECT_EQ(
      countAnswer(*rig.store,
                  prefixes + "SELECT (COUNT(*) AS ?n) WHERE {"
                             " <https://w3id.org/rkg/kgr#onto> a/rdfs:subClassOf* sem:Event }",
                  true),
      1u);
}

}  // namespace
}  // namespace rkg::executor::testing
