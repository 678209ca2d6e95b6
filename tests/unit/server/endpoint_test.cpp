// SPDX-License-Identifier: MIT
// The routes as functions: Graph Store Protocol status codes, auth, limits, queries and
// updates through the real engine, all without sockets.
#include "server/endpoint.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>

#include "query/update/engine_evaluator.h"

using namespace rkg::server;

namespace {

class EndpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("rkg_endpoint_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    store_ = std::make_unique<rkg::storage::QuadStore>((dir_ / "s.db").string());
    writer_ = std::make_unique<rkg::storage::WriterQueue>(*store_);
    queries_ = makeEngineQueryService();
    evaluator_ = rkg::query::update::makeEngineEvaluator();
    rebuild({});
  }
  void TearDown() override {
    endpoint_.reset();
    writer_.reset();
    store_.reset();
    std::filesystem::remove_all(dir_);
  }
  void rebuild(std::vector<std::string> tokens) {
    endpoint_ = std::make_unique<Endpoint>(config_, *store_, *writer_, *queries_, evaluator_.get(),
                                           std::move(tokens), metrics_);
  }
  static HttpRequest req(std::string method, std::string path, std::string query,
                         std::vector<std::pair<std::string, std::string>> headers = {},
                         std::string body = {}) {
    return HttpRequest{std::move(method), std::move(path), std::move(query), std::move(headers),
                       std::move(body)};
  }
  /// The whole body, draining a stream.
  static std::string body(const Reply& r) {
    if (!r.stream) return r.body;
    std::string out;
    r.stream([&](std::string_view c) {
      out += c;
      return true;
    });
    return out;
  }
  Reply data(std::string method, std::string query, std::string contentType = {},
             std::string b = {}, std::string accept = {}) {
    std::vector<std::pair<std::string, std::string>> h;
    if (!contentType.empty()) h.emplace_back("content-type", contentType);
    if (!accept.empty()) h.emplace_back("accept", accept);
    return endpoint_->graphStore(
        req(std::move(method), "/data", std::move(query), h, std::move(b)));
  }
  Reply update(std::string text, std::vector<std::pair<std::string, std::string>> h = {}) {
    h.emplace_back("content-type", "application/sparql-update");
    return endpoint_->sparql(req("POST", "/sparql", "", h, std::move(text)));
  }
  Reply select(std::string formEncodedQuery, std::string accept = {}) {
    std::vector<std::pair<std::string, std::string>> h;
    if (!accept.empty()) h.emplace_back("accept", accept);
    return endpoint_->sparql(req("GET", "/sparql", "query=" + formEncodedQuery, h));
  }

  std::filesystem::path dir_;
  ServerConfig config_;
  Metrics metrics_;
  std::unique_ptr<rkg::storage::QuadStore> store_;
  std::unique_ptr<rkg::storage::WriterQueue> writer_;
  std::unique_ptr<QueryService> queries_;
  std::unique_ptr<rkg::query::update::PatternEvaluator> evaluator_;
  std::unique_ptr<Endpoint> endpoint_;
};

}  // namespace

TEST_F(EndpointTest, GraphStoreRoundTripAndStatusCodes) {
  const std::string g = "graph=http%3A%2F%2Fex%2Fg";
  EXPECT_EQ(data("GET", g).status, 404);
  EXPECT_EQ(data("PUT", g, "text/turtle", "<http://a> <http://p> 1 .").status, 201);
  EXPECT_EQ(data("PUT", g, "text/turtle", "<http://a> <http://p> 2 .").status, 204);
  EXPECT_EQ(data("POST", g, "application/n-triples",
                 "<http://a> <http://p> \"3\"^^<http://www.w3.org/2001/XMLSchema#integer> .\n")
                .status,
            204);
  Reply got = data("GET", g, "", "", "application/n-triples");
  EXPECT_EQ(got.status, 200);
  EXPECT_EQ(got.contentType, "application/n-triples");
  std::string text = body(got);
  EXPECT_EQ(text.find("\"1\""), std::string::npos) << "PUT replaced the graph";
  EXPECT_NE(text.find("<http://a> <http://p> \"2\"^^<http://www.w3.org/2001/XMLSchema#integer> ."),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\"3\"^^"), std::string::npos);
  Reply head = data("HEAD", g, "", "", "text/turtle");
  EXPECT_EQ(head.status, 200);
  EXPECT_FALSE(head.stream);
  Reply quads = data("GET", g, "", "", "application/n-quads");
  EXPECT_NE(body(quads).find("<http://ex/g> ."), std::string::npos);
  EXPECT_EQ(data("GET", g, "", "", "image/png").status, 406);
  EXPECT_EQ(data("PUT", g, "application/pdf", "x").status, 415);
  EXPECT_EQ(data("PUT", g, "", "x").status, 415);
  Reply bad = data("PUT", g, "text/turtle", "<http://a> <http://p> .");
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(bad.body.find("line 1"), std::string::npos) << bad.body;
  EXPECT_EQ(data("DELETE", g).status, 204);
  EXPECT_EQ(data("DELETE", g).status, 404);
  EXPECT_EQ(data("GET", g).status, 404);
  EXPECT_EQ(data("POST", "default", "application/trig", "{ <http://d> <http://p> 1 }").status, 204);
  EXPECT_NE(body(data("GET", "default", "", "", "text/turtle")).find("<http://d>"),
            std::string::npos);
  EXPECT_EQ(data("PATCH", "default").status, 405);
  EXPECT_EQ(data("GET", "").status, 400);
  // POST to the store itself makes a new graph and says where.
  Reply made = data("POST", "", "text/turtle", "<http://n> <http://p> 1 .");
  EXPECT_EQ(made.status, 201);
  ASSERT_EQ(made.headers.size(), 1u);
  EXPECT_EQ(made.headers[0].first, "Location");
  std::string iri = made.headers[0].second;
  EXPECT_EQ(iri.rfind("http://localhost/data/", 0), 0u) << iri;
  std::string encoded;
  for (char c : iri)
    encoded += (c == ':' || c == '/') ? (c == ':' ? "%3A" : "%2F") : std::string(1, c);
  EXPECT_NE(
      body(data("GET", "graph=" + encoded, "", "", "application/n-triples")).find("<http://n>"),
      std::string::npos);
}

TEST_F(EndpointTest, WritesNeedATokenWhenConfigured) {
  rebuild({"s3cret"});
  Reply none = data("PUT", "default", "text/turtle", "");
  EXPECT_EQ(none.status, 401);
  ASSERT_FALSE(none.headers.empty());
  EXPECT_EQ(none.headers[0].first, "WWW-Authenticate");
  EXPECT_EQ(update("CLEAR ALL", {{"authorization", "Bearer wrong"}}).status, 403);
  EXPECT_EQ(update("CLEAR ALL", {{"authorization", "Bearer s3cret"}}).status, 200);
  // Digests of equal length are compared: neither a prefix nor a longer token passes.
  EXPECT_EQ(update("CLEAR ALL", {{"authorization", "Bearer s3cre"}}).status, 403)
      << "a prefix of a token";
  EXPECT_EQ(update("CLEAR ALL", {{"authorization", "Bearer s3cret2"}}).status, 403);
  rebuild({"s3cret", "other"});
  EXPECT_EQ(update("CLEAR ALL", {{"authorization", "Bearer other"}}).status, 200);
  EXPECT_EQ(data("GET", "default").status, 200) << "reads need no token";
  EXPECT_EQ(select("ASK%7B%7D").status, 200);
}

TEST_F(EndpointTest, ReadOnlyRefusesWrites) {
  config_.readOnly = true;
  EXPECT_EQ(update("CLEAR ALL").status, 403);
  EXPECT_EQ(data("DELETE", "default").status, 403);
}

TEST_F(EndpointTest, QueriesInEveryFormat) {
  ASSERT_EQ(update("INSERT DATA { <http://a> <http://p> \"x\" . GRAPH <http://g> { <http://b> "
                   "<http://p> 2 } }")
                .status,
            200);
  const std::string q = "SELECT+%3Fs+WHERE+%7B+%3Fs+%3Fp+%3Fo+%7D";
  Reply json = select(q, "application/sparql-results+json");
  EXPECT_EQ(json.contentType, "application/sparql-results+json");
  EXPECT_NE(body(json).find("\"value\":\"http://a\""), std::string::npos);
  EXPECT_EQ(body(json).find("http://b"), std::string::npos) << "default graph is the store's own";
  EXPECT_NE(body(select(q, "application/sparql-results+xml")).find("<uri>http://a</uri>"),
            std::string::npos);
  EXPECT_EQ(body(select(q, "text/csv")), "s\r\nhttp://a\r\n");
  EXPECT_EQ(body(select(q, "text/tab-separated-values")), "?s\n<http://a>\n");
  EXPECT_EQ(select(q, "image/png").status, 406);
  EXPECT_NE(body(select(q + "&union-default-graph=true", "text/csv")).find("http://b"),
            std::string::npos);
  for (int run = 0; run < 3; ++run) {  // the later runs on the calling thread
    Reply construct = select("CONSTRUCT+WHERE+%7B+%3Fs+%3Fp+%3Fo+%7D", "application/n-triples");
    EXPECT_EQ(construct.contentType, "application/n-triples");
    EXPECT_EQ(body(construct), "<http://a> <http://p> \"x\" .\n") << run;
  }
  EXPECT_EQ(select("CONSTRUCT+WHERE+%7B+%3Fs+%3Fp+%3Fo+%7D", "text/csv").status, 406);
  EXPECT_NE(body(select("ASK+%7B%7D", "application/sparql-results+json")).find("true"),
            std::string::npos);
}

TEST_F(EndpointTest, ACheapQueryRunsOnTheCallingThreadAndALargeAnswerStillStreams) {
  ASSERT_EQ(update("INSERT DATA { <http://a> <http://p> \"x\" }").status, 200);
  const std::string q = "SELECT+%3Fs+%3Fo+WHERE+%7B+%3Fs+%3Fp+%3Fo+%7D";
  const std::string one = "s,o\r\nhttp://a,x\r\n";
  // The first runs go to a query thread (the first may be slow: statistics, caches); once a
  // run was cheap, the next runs on the calling thread, with the same answer, whole.
  EXPECT_EQ(body(select(q, "text/csv")), one);
  EXPECT_EQ(body(select(q, "text/csv")), one);
  const std::uint64_t here = metrics_.queriesHere.load();
  Reply again = select(q, "text/csv");
  EXPECT_FALSE(again.stream);
  EXPECT_EQ(again.body, one);
  EXPECT_EQ(again.contentType, "text/csv; charset=utf-8");
  EXPECT_EQ(metrics_.queriesHere.load(), here + 1);
  EXPECT_EQ(select(q, "image/png").status, 406);  // negotiation still per request
  // Its answer now outgrows a whole reply: it runs again on a query thread, complete.
  std::string big = "INSERT DATA {";
  for (int i = 0; i < 5000; ++i)
    big += " <http://s" + std::to_string(i) + "> <http://p> \"" + std::string(60, 'v') + "\" .";
  ASSERT_EQ(update(big + " }").status, 200);
  std::string all = body(select(q, "text/csv"));
  EXPECT_EQ(std::count(all.begin(), all.end(), '\n'), 5002);
  EXPECT_NE(all.find("http://s4999," + std::string(60, 'v') + "\r\n"), std::string::npos);
  EXPECT_EQ(metrics_.queriesHere.load(), here + 1);
}

TEST_F(EndpointTest, CheapQueryUsZeroKeepsEveryQueryOnTheQueryThreads) {
  config_.cheapQueryMicros = 0;
  rebuild({});
  ASSERT_EQ(update("INSERT DATA { <http://a> <http://p> \"x\" }").status, 200);
  const std::string q = "SELECT+%3Fs+%3Fo+WHERE+%7B+%3Fs+%3Fp+%3Fo+%7D";
  const std::uint64_t here = metrics_.queriesHere.load();
  for (int i = 0; i < 5; ++i) EXPECT_EQ(body(select(q, "text/csv")), "s,o\r\nhttp://a,x\r\n");
  EXPECT_EQ(metrics_.queriesHere.load(), here);
}

TEST_F(EndpointTest, ACheapQueryThatGotSlowIsStoppedOnTheCallingThreadAndRunsOnThePool) {
  // Cheap on one triple; a three-way cross product with a filter over 150 once the data grew
  // (3.4 million solutions, far beyond the 20 ms that a run on the calling thread may take).
  // No query deadline: under a loaded machine (ctest -j2) the SCHED_IDLE query thread can take
  // tens of seconds of wall time for the 1.5 s of CPU the count needs.
  config_.queryTimeoutMs = 0;
  // The one-triple runs must count as cheap even under AddressSanitizer (there they took more
  // than the 1 ms default of CPU); the 20 ms cap on a calling-thread run is what is tested.
  config_.cheapQueryMicros = 50000;
  rebuild({});
  const std::string q =
      "SELECT+(COUNT(*)+AS+%3Fn)+WHERE+%7B+%3Fa+%3Chttp://p%3E+%3Fx+.+%3Fb+%3Chttp://p%3E+%3Fy+.+"
      "%3Fc+%3Chttp://p%3E+%3Fz+FILTER(%3Fx+%2B+%3Fy+%2B+%3Fz+%3E+-1)+%7D";
  ASSERT_EQ(update("INSERT DATA { <http://s> <http://p> 1 }").status, 200);
  EXPECT_EQ(body(select(q, "text/csv")), "n\r\n1\r\n");
  EXPECT_EQ(body(select(q, "text/csv")), "n\r\n1\r\n");
  const std::uint64_t here = metrics_.queriesHere.load();
  EXPECT_EQ(body(select(q, "text/csv")), "n\r\n1\r\n");
  ASSERT_EQ(metrics_.queriesHere.load(), here + 1);  // known to be cheap now
  std::string more = "INSERT DATA {";
  for (int i = 0; i < 150; ++i)
    more += " <http://s" + std::to_string(i) + "> <http://p> " + std::to_string(i) + " .";
  ASSERT_EQ(update(more + " }").status, 200);
  // 151 subjects: 151^3 solutions, counted in full on a query thread (no 504).
  Reply r = select(q, "text/csv");
  EXPECT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(body(r), "n\r\n" + std::to_string(151 * 151 * 151) + "\r\n");
  EXPECT_EQ(metrics_.queriesHere.load(), here + 1);
}

TEST_F(EndpointTest, ErrorsCarryTheParserPosition) {
  Reply r = select("SELECT+%3Fs+WHERE+%7B+%3Fs");
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body.find("line 1, column"), std::string::npos) << r.body;
  Reply u = update("INSERT DATA {\n <http://a> <http://p> }");
  EXPECT_EQ(u.status, 400);
  EXPECT_NE(u.body.find("line 2"), std::string::npos) << u.body;
  EXPECT_EQ(update("DROP GRAPH <http://missing>").status, 500) << "an execution error";
  EXPECT_EQ(update("LOAD <http://example.org/x.ttl>").status, 403);
}

TEST_F(EndpointTest, TooManyQueriesGet503WithRetryAfter) {
  config_.maxConcurrentQueries = 1;
  config_.retryAfterSeconds = 7;
  metrics_.queriesRunning = 1;  // as if one query were running
  Reply r = select("ASK%7B%7D");
  EXPECT_EQ(r.status, 503);
  ASSERT_FALSE(r.headers.empty());
  EXPECT_EQ(r.headers[0], (std::pair<std::string, std::string>{"Retry-After", "7"}));
  metrics_.queriesRunning = 0;
  EXPECT_EQ(select("ASK%7B%7D").status, 200);
}

TEST_F(EndpointTest, ResultRowLimit) {
  config_.maxResultRows = 2;
  update("INSERT DATA { <http://a> <http://p> 1, 2, 3, 4 }");
  // Every run, on a query thread or (once known to be cheap) on the calling one.
  for (int run = 0; run < 3; ++run)
    EXPECT_EQ(body(select("SELECT+%3Fo+%7B%3Fs+%3Fp+%3Fo%7D", "text/csv")).size(),
              std::string("o\r\n1\r\n2\r\n").size())
        << run;
  EXPECT_GE(metrics_.queriesHere.load(), 1u);
}

TEST_F(EndpointTest, ServiceDescriptionAndMetrics) {
  Reply sd = endpoint_->sparql(req("GET", "/sparql", "", {{"host", "127.0.0.1:7878"}}));
  EXPECT_EQ(sd.status, 200);
  EXPECT_NE(sd.body.find("sd:endpoint <http://127.0.0.1:7878/sparql>"), std::string::npos);
  Reply m = endpoint_->metrics();
  EXPECT_NE(m.body.find("rkg_requests_total{kind=\"query\"}"), std::string::npos);
  EXPECT_NE(m.body.find("rkg_store_bytes"), std::string::npos);
  EXPECT_EQ(endpoint_->health().status, 200);
}

TEST_F(EndpointTest, MetricsReportRegisteredGaugesAndTheWriteAheadLog) {
  std::atomic<int> running{0};
  metrics_.addGauge("rkg_executor_running", "1 while a task runs.",
                    [&] { return static_cast<double>(running.load()); });
  metrics_.addGauge(
      "rkg_executor_tasks", "Tasks by state.", [] { return 3.0; }, "state=\"queued\"");
  metrics_.addGauge(
      "rkg_executor_tasks", "Tasks by state.", [] { return 12345678901.0; }, "state=\"done\"");
  metrics_.addCounter("rkg_executor_ticks_total", "Ticks.", [] { return 7.0; });
  metrics_.addGauge("rkg_broken", "Throws.", []() -> double { throw std::runtime_error("x"); });
  running = 1;
  std::string m = endpoint_->metrics().body;
  EXPECT_NE(m.find("\nrkg_executor_running 1\n"), std::string::npos) << m;
  // The built-in placeholder gives way to the registered gauge.
  EXPECT_EQ(m.find("not wired"), std::string::npos);
  EXPECT_NE(m.find("rkg_executor_tasks{state=\"queued\"} 3\n"), std::string::npos);
  EXPECT_NE(m.find("rkg_executor_tasks{state=\"done\"} 12345678901\n"), std::string::npos);
  std::size_t help = m.find("# HELP rkg_executor_tasks");
  ASSERT_NE(help, std::string::npos);
  EXPECT_EQ(m.find("# HELP rkg_executor_tasks", help + 1), std::string::npos);  // once
  EXPECT_NE(m.find("# TYPE rkg_executor_ticks_total counter\nrkg_executor_ticks_total 7\n"),
            std::string::npos);
  EXPECT_EQ(m.find("\nrkg_broken "), std::string::npos);  // a failing probe is left out
  EXPECT_NE(m.find("\nrkg_wal_pages "), std::string::npos);
  EXPECT_NE(m.find("\nrkg_checkpoints_total "), std::string::npos);
  running = 0;
  EXPECT_NE(endpoint_->metrics().body.find("\nrkg_executor_running 0\n"), std::string::npos);
}
