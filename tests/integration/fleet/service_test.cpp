// SPDX-License-Identifier: MIT
// SERVICE (issue 16 step 4) in the evaluator, against a "remote" that is a second rkg store
// answering the very query text the evaluator sends: solutions joined, outer bindings sent as
// VALUES in batches (1,000 outer rows: at most 10 requests), SILENT, the deadline passed on,
// and the HTTP client's allow list and JSON results reader.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <set>
#include <string>

#include "query/engine.h"
#include "query/error.h"
#include "query/eval/service.h"
#include "query/results/writer.h"
#include "server/protocol.h"
#include "server/service_client.h"
#include "storage/quad_store.h"
#include "storage/rdf_syntax.h"
#include "tests/unit/storage/test_util.h"

namespace {

using namespace rkg;

using storage::testing::TempDb;

void load(storage::QuadStore& store, const std::string& trig) {
  auto txn = store.write();
  storage::ParseOptions po;
  po.syntax = storage::RdfSyntax::TriG;
  storage::parseString(
      trig, po,
      [&](const storage::TermView& s, const storage::TermView& p, const storage::TermView& o,
          const storage::TermView& g) {
        txn.insert(storage::Quad{txn.intern(s), txn.intern(p), txn.intern(o),
                                 g.value.empty() ? storage::kDefaultGraph : txn.intern(g)});
      });
  txn.commit();
}

/// Rows of a SELECT answer as "?a=term ?b=term" strings.
std::multiset<std::string> select(const query::QueryEngine& engine, storage::QuadStore& store,
                                  const std::string& q, const query::QueryOptions& o) {
  auto txn = store.read();
  query::results::TableBuilder table;
  query::WriterSink sink(table, {});
  engine.execute(txn, q, o, sink);
  std::multiset<std::string> out;
  const auto& t = table.result().table;
  for (const auto& row : t.rows) {
    std::string s;
    for (std::size_t i = 0; i < t.variables.size(); ++i)
      if (row[i]) s += "?" + t.variables[i] + "=" + storage::toNTriples(*row[i]) + " ";
    out.insert(s);
  }
  return out;
}

/// The remote endpoint: runs the text it is sent on its own store.
class StoreService final : public query::eval::ServiceClient {
 public:
  explicit StoreService(storage::QuadStore& store) : store_(store) {}
  void check(const std::string& endpoint) const override {
    if (endpoint.rfind("http://remote.test/", 0) != 0)
      throw server::ProtocolError(403, "not allowed: " + endpoint);
  }
  void call(const query::eval::ServiceCall& call, query::eval::ServiceSink& sink) const override {
    ++requests;
    lastQuery = call.query;
    deadline = call.deadline;
    if (fail) throw std::runtime_error("remote down");
    auto txn = store_.read();
    query::results::TableBuilder table;
    query::WriterSink w(table, {});
    engine_.execute(txn, call.query, {}, w);
    const auto& t = table.result().table;
    sink.variables(t.variables);
    for (const auto& row : t.rows) {
      std::vector<std::optional<storage::Term>> r;
      for (const auto& v : row) r.push_back(v ? std::optional<storage::Term>(*v) : std::nullopt);
      sink.row(r);
    }
  }
  mutable int requests = 0;
  mutable std::string lastQuery;
  mutable std::optional<std::chrono::steady_clock::time_point> deadline;
  bool fail = false;

 private:
  storage::QuadStore& store_;
  query::QueryEngine engine_;
};

struct Federation : ::testing::Test {
  TempDb localDb, remoteDb;
  storage::QuadStore local{localDb.path()}, remote{remoteDb.path()};
  StoreService service{remote};
  query::QueryEngine engine;
  query::QueryOptions options;
  void SetUp() override { options.services = &service; }
};

TEST_F(Federation, JoinsRemoteSolutionsWithLocalRows) {
  load(local, R"(<http://ex/t1> <http://ex/object> <http://ex/can> .
                 <http://ex/t2> <http://ex/object> <http://ex/pen> .
                 <http://ex/t3> <http://ex/object> <http://ex/cup> .)");
  load(remote, R"(@prefix ex: <http://ex/> .
                  ex:can ex:label "can"@en . ex:pen ex:label "pen"@en . ex:mug ex:label "mug" .)");
  auto rows = select(engine, local,
                     "PREFIX ex: <http://ex/> SELECT ?t ?l WHERE { ?t ex:object ?o . "
                     "SERVICE <http://remote.test/sparql> { ?o ex:label ?l } }",
                     options);
  EXPECT_EQ(rows, (std::multiset<std::string>{"?t=<http://ex/t1> ?l=\"can\"@en ",
                                              "?t=<http://ex/t2> ?l=\"pen\"@en "}));
  EXPECT_EQ(service.requests, 1);
  // The prologue goes with the pattern; the outer bindings as VALUES.
  EXPECT_NE(service.lastQuery.find("PREFIX ex: <http://ex/>"), std::string::npos);
  EXPECT_NE(service.lastQuery.find("VALUES ( ?o )"), std::string::npos) << service.lastQuery;
  EXPECT_NE(service.lastQuery.find("<http://ex/can>"), std::string::npos);
}

TEST_F(Federation, AThousandOuterBindingsTakeAtMostTenRequests) {
  std::string local1, remote1;
  for (int i = 0; i < 1000; ++i) {
    local1 += "<http://ex/task" + std::to_string(i) + "> <http://ex/object> <http://ex/obj" +
              std::to_string(i % 250) + "> .\n";
    if (i < 250)
      remote1 += "<http://ex/obj" + std::to_string(i) + "> <http://ex/weight> " +
                 std::to_string(i) + " .\n";
  }
  load(local, local1);
  load(remote, remote1);
  auto rows = select(engine, local,
                     "SELECT ?t ?w WHERE { ?t <http://ex/object> ?o . SERVICE "
                     "<http://remote.test/sparql> { ?o <http://ex/weight> ?w } }",
                     options);
  EXPECT_EQ(rows.size(), 1000u);
  EXPECT_LE(service.requests, 10);
  EXPECT_GE(service.requests, 3);  // batches, not one request of everything
}

TEST_F(Federation, AServiceAloneRunsOnce) {
  load(remote, "<http://ex/a> <http://ex/p> 1 . <http://ex/b> <http://ex/p> 2 .");
  auto rows =
      select(engine, local,
             "SELECT * WHERE { SERVICE <http://remote.test/x> { ?s <http://ex/p> ?v } }", options);
  EXPECT_EQ(rows.size(), 2u);
  EXPECT_EQ(service.requests, 1);
}

TEST_F(Federation, SilentTurnsAFailureIntoOneEmptySolution) {
  load(local, "<http://ex/t1> <http://ex/object> <http://ex/can> .");
  service.fail = true;
  auto rows = select(engine, local,
                     "SELECT ?t ?l WHERE { ?t <http://ex/object> ?o . SERVICE SILENT "
                     "<http://remote.test/sparql> { ?o <http://ex/label> ?l } }",
                     options);
  EXPECT_EQ(rows, (std::multiset<std::string>{"?t=<http://ex/t1> "}));
  EXPECT_THROW(select(engine, local,
                      "SELECT ?t ?l WHERE { ?t <http://ex/object> ?o . SERVICE "
                      "<http://remote.test/sparql> { ?o <http://ex/label> ?l } }",
                      options),
               std::runtime_error);
}

TEST_F(Federation, TheDeadlineGoesToTheRemoteCall) {
  load(remote, "<http://ex/a> <http://ex/p> 1 .");
  options.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  select(engine, local, "SELECT * WHERE { SERVICE <http://remote.test/x> { ?s ?p ?v } }", options);
  ASSERT_TRUE(service.deadline.has_value());
  EXPECT_EQ(*service.deadline, *options.deadline);
}

TEST_F(Federation, AnEndpointNotAllowedIsRefusedBeforeAnyRequest) {
  try {
    select(engine, local, "SELECT * WHERE { SERVICE <http://169.254.169.254/latest> { ?s ?p ?o } }",
           options);
    FAIL() << "no refusal";
  } catch (const server::ProtocolError& e) {
    EXPECT_EQ(e.status, 403);
  }
  EXPECT_EQ(service.requests, 0);
}

TEST(HttpServiceClient, AllowsOnlyItsPrefixes) {
  server::HttpServiceClient none({});
  EXPECT_THROW(none.check("http://127.0.0.1:1/sparql"), server::ProtocolError);
  server::HttpServiceClient some({"http://fleet.test/", "http://127.0.0.1:8890/sparql"});
  EXPECT_NO_THROW(some.check("http://fleet.test/sparql"));
  EXPECT_NO_THROW(some.check("http://127.0.0.1:8890/sparql"));
  EXPECT_THROW(some.check("http://127.0.0.1:8891/sparql"), server::ProtocolError);
  EXPECT_THROW(some.check("http://fleet.tester/sparql"), server::ProtocolError);
}

TEST(HttpServiceClient, ReadsJsonResultsAsVirtuosoWritesThem) {
  struct Sink final : query::eval::ServiceSink {
    std::vector<std::string> vars;
    std::vector<std::vector<std::optional<storage::Term>>> rows;
    void variables(const std::vector<std::string>& n) override { vars = n; }
    void row(std::span<const std::optional<storage::Term>> v) override {
      rows.emplace_back(v.begin(), v.end());
    }
  } sink;
  server::readJsonResults(
      R"({"head": {"link": [], "vars": ["a", "b"]}, "results": {"bindings": [
          {"a": {"type": "uri", "value": "http://ex/x"},
           "b": {"type": "typed-literal", "datatype": "http://www.w3.org/2001/XMLSchema#integer", "value": "1"}},
          {"a": {"type": "bnode", "value": "b0"}},
          {"b": {"type": "literal", "xml:lang": "en", "value": "hi"}}]}})",
      "svc1_", sink);
  ASSERT_EQ(sink.vars, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(sink.rows.size(), 3u);
  EXPECT_EQ(*sink.rows[0][0], storage::Term::iri("http://ex/x"));
  EXPECT_EQ(*sink.rows[0][1],
            storage::Term::literal("1", "http://www.w3.org/2001/XMLSchema#integer"));
  EXPECT_EQ(*sink.rows[1][0], storage::Term::blank("svc1_b0"));
  EXPECT_FALSE(sink.rows[1][1].has_value());
  EXPECT_EQ(*sink.rows[2][1], storage::Term::langLiteral("hi", "en"));
  EXPECT_THROW(server::readJsonResults("<sparql/>", "", sink), query::EvaluationError);
}

}  // namespace
