// SPDX-License-Identifier: MIT
// SPARQL Update execution on a store: data, WHERE forms, graph management, LOAD confinement.
#include "query/update/update.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "query/parse/parser.h"
#include "query/update/engine_evaluator.h"
#include "storage/rdf_syntax.h"

using namespace rkg::query::update;
using rkg::query::UpdateError;
using namespace rkg::storage;

namespace {

class UpdateTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("rkg_update_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_ / "load");
    store_ = std::make_unique<QuadStore>((dir_ / "s.db").string());
    evaluator_ = makeEngineEvaluator();
    options_.evaluator = evaluator_.get();
    options_.loadDir = (dir_ / "load").string();
  }
  void TearDown() override {
    store_.reset();
    std::filesystem::remove_all(dir_);
  }
  UpdateResult run(const std::string& text) {
    auto parsed = rkg::query::parse::parseUpdate(text);
    auto txn = store_->write();
    auto r = execute(txn, parsed, options_);
    txn.commit();
    return r;
  }
  std::uint64_t count(std::optional<std::string> graph = std::nullopt) {
    auto r = store_->read();
    QuadPattern p;
    if (graph) {
      auto id = r.lookup(Term::iri(*graph));
      if (!id) return 0;
      p.g = *id;
    } else {
      p.g = kDefaultGraph;
    }
    return r.count(p);
  }
  bool graphExists(const std::string& g) {
    auto r = store_->read();
    auto id = r.lookup(Term::iri(g));
    return id && r.graphExists(*id);
  }
  std::filesystem::path dir_;
  std::unique_ptr<QuadStore> store_;
  std::unique_ptr<PatternEvaluator> evaluator_;
  UpdateOptions options_;
};

}  // namespace

TEST_F(UpdateTest, InsertAndDeleteData) {
  auto r = run(
      "INSERT DATA { <http://a> <http://p> 1, 2 . GRAPH <http://g> { <http://a> <http://p> 3 } }");
  EXPECT_EQ(r.inserted, 3u);
  EXPECT_EQ(count(), 2u);
  EXPECT_EQ(count("http://g"), 1u);
  r = run("DELETE DATA { <http://a> <http://p> 1 . <http://a> <http://p> 99 }");
  EXPECT_EQ(r.deleted, 1u);
  EXPECT_EQ(count(), 1u);
}

TEST_F(UpdateTest, BlankNodesInInsertDataAreFreshPerRequest) {
  options_.blankPrefix = "r1_";
  run("INSERT DATA { _:x <http://p> 1 }");
  options_.blankPrefix = "r2_";
  run("INSERT DATA { _:x <http://p> 1 }");
  EXPECT_EQ(count(), 2u);
}

TEST_F(UpdateTest, DeleteInsertWhereWithWith) {
  run("INSERT DATA { GRAPH <http://g> { <http://a> <http://age> 1 . <http://b> <http://age> 2 } }");
  auto r =
      run("WITH <http://g> DELETE { ?s <http://age> ?o } INSERT { ?s <http://age> ?n } "
          "WHERE { ?s <http://age> ?o BIND(?o + 10 AS ?n) }");
  EXPECT_EQ(r.deleted, 2u);
  EXPECT_EQ(r.inserted, 2u);
  auto snap = store_->read();
  EXPECT_TRUE(snap.lookup(Term::literal("11", vocab::kXsdInteger)).has_value());
  EXPECT_EQ(count("http://g"), 2u);
  EXPECT_EQ(count(), 0u);
}

TEST_F(UpdateTest, UsingAndUsingNamedDefineTheWhereDataset) {
  run("INSERT DATA { GRAPH <http://g1> { <http://a> <http://p> 1 } GRAPH <http://g2> { <http://b> "
      "<http://p> 2 } }");
  run("INSERT { ?s <http://copied> ?o } USING <http://g1> WHERE { ?s <http://p> ?o }");
  EXPECT_EQ(count(), 1u);  // only g1's triple matched, and went to the default graph
  run("INSERT { ?s <http://named> ?g } USING NAMED <http://g2> WHERE { GRAPH ?g { ?s ?p ?o } }");
  EXPECT_EQ(count(), 2u);
  options_.usingGraphs = {"http://g2"};
  run("INSERT { ?s <http://proto> ?o } WHERE { ?s <http://p> ?o }");
  EXPECT_EQ(count(), 3u);
  EXPECT_THROW(run("INSERT { ?s <http://x> ?o } USING <http://g1> WHERE { ?s ?p ?o }"),
               UpdateError);
}

TEST_F(UpdateTest, DeleteWhere) {
  run("INSERT DATA { <http://a> <http://p> 1 . <http://b> <http://p> 2 . <http://a> <http://q> 3 "
      "GRAPH <http://g> { <http://a> <http://p> 4 } }");
  auto r = run("DELETE WHERE { <http://a> ?p ?o }");
  EXPECT_EQ(r.deleted, 2u);
  EXPECT_EQ(count(), 1u);
  EXPECT_EQ(count("http://g"), 1u);
  run("DELETE WHERE { GRAPH <http://g> { ?s ?p ?o } }");
  EXPECT_EQ(count("http://g"), 0u);
}

TEST_F(UpdateTest, WhereWithoutEvaluatorIsNotImplemented) {
  options_.evaluator = nullptr;
  EXPECT_THROW(run("DELETE WHERE { ?s ?p ?o }"), rkg::query::NotImplemented);
}

TEST_F(UpdateTest, GraphManagement) {
  run("CREATE GRAPH <http://e>");
  EXPECT_TRUE(graphExists("http://e"));
  EXPECT_THROW(run("CREATE GRAPH <http://e>"), UpdateError);
  run("CREATE SILENT GRAPH <http://e>");
  EXPECT_THROW(run("DROP GRAPH <http://missing>"), UpdateError);
  run("DROP SILENT GRAPH <http://missing>");
  EXPECT_THROW(run("CLEAR GRAPH <http://missing>"), UpdateError);
  run("INSERT DATA { <http://a> <http://p> 1 GRAPH <http://g> { <http://a> <http://p> 2 } }");
  run("CLEAR GRAPH <http://g>");
  EXPECT_EQ(count("http://g"), 0u);
  run("DROP GRAPH <http://e>");
  EXPECT_FALSE(graphExists("http://e"));
  run("CLEAR DEFAULT");
  EXPECT_EQ(count(), 0u);
  run("INSERT DATA { <http://a> <http://p> 1 GRAPH <http://g> { <http://a> <http://p> 2 } }");
  run("DROP ALL");
  EXPECT_EQ(count(), 0u);
  EXPECT_FALSE(graphExists("http://g"));
}

TEST_F(UpdateTest, CopyMoveAdd) {
  run("INSERT DATA { <http://a> <http://p> 1 GRAPH <http://g> { <http://b> <http://p> 2 } "
      "GRAPH <http://h> { <http://c> <http://p> 3 } }");
  run("COPY <http://g> TO <http://h>");
  EXPECT_EQ(count("http://h"), 1u);
  EXPECT_EQ(count("http://g"), 1u);
  run("ADD DEFAULT TO <http://h>");
  EXPECT_EQ(count("http://h"), 2u);
  run("MOVE <http://h> TO DEFAULT");
  EXPECT_EQ(count(), 2u);
  EXPECT_FALSE(graphExists("http://h"));
  EXPECT_THROW(run("COPY <http://missing> TO DEFAULT"), UpdateError);
  run("COPY SILENT <http://missing> TO DEFAULT");
  EXPECT_EQ(count(), 2u);
  run("MOVE <http://g> TO <http://g>");
  EXPECT_EQ(count("http://g"), 1u);
}

TEST_F(UpdateTest, SeveralOperationsInOneRequestAreAllOrNothing) {
  run("INSERT DATA { <http://a> <http://p> 1 }");
  auto parsed = rkg::query::parse::parseUpdate(
      "INSERT DATA { <http://b> <http://p> 2 } ; DROP GRAPH <http://missing>");
  {
    auto txn = store_->write();
    EXPECT_THROW(execute(txn, parsed, options_), UpdateError);
  }  // rolled back
  EXPECT_EQ(count(), 1u);
}

TEST_F(UpdateTest, LoadIsConfinedToTheLoadFolder) {
  std::ofstream(dir_ / "load" / "d.ttl") << "<http://l> <http://p> 1 .\n";
  std::ofstream(dir_ / "secret.ttl") << "<http://secret> <http://p> 1 .\n";
  std::string inside = "file://" + (dir_ / "load" / "d.ttl").string();
  run("LOAD <" + inside + "> INTO GRAPH <http://loaded>");
  EXPECT_EQ(count("http://loaded"), 1u);
  auto refused = [&](const std::string& iri) {
    try {
      run("LOAD <" + iri + ">");
    } catch (const UpdateError& e) {
      return e.kind == UpdateError::Kind::Forbidden;
    }
    return false;
  };
  EXPECT_TRUE(refused("file://" + (dir_ / "secret.ttl").string()));
  EXPECT_TRUE(refused("file://" + (dir_ / "load" / ".." / "secret.ttl").string()));
  EXPECT_TRUE(refused("file://" + (dir_ / "load" / "%2e%2e" / "secret.ttl").string()));
  EXPECT_TRUE(refused("http://example.org/data.ttl"));
  EXPECT_TRUE(refused("file://otherhost" + (dir_ / "load" / "d.ttl").string()));
  run("LOAD SILENT <http://example.org/data.ttl>");
  options_.loadDir.clear();
  EXPECT_TRUE(refused(inside));
}

TEST_F(UpdateTest, LoadOfABadDocumentFails) {
  std::ofstream(dir_ / "load" / "bad.ttl") << "<http://l> <http://p> .\n";
  EXPECT_THROW(run("LOAD <file://" + (dir_ / "load" / "bad.ttl").string() + ">"), SyntaxError);
  run("LOAD SILENT <file://" + (dir_ / "load" / "bad.ttl").string() + ">");
  EXPECT_EQ(count(), 0u);
}
