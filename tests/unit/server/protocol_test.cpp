// SPDX-License-Identifier: MIT
// SPARQL Protocol and Graph Store Protocol requests parsed into values, without sockets.
#include "server/protocol.h"

#include <gtest/gtest.h>

using namespace rkg::server;

namespace {
HttpRequest make(std::string method, std::string query, std::string contentType = {},
                 std::string body = {}) {
  HttpRequest r;
  r.method = std::move(method);
  r.path = "/sparql";
  r.query = std::move(query);
  if (!contentType.empty()) r.headers.emplace_back("content-type", contentType);
  r.headers.emplace_back("accept", "text/csv");
  r.body = std::move(body);
  return r;
}

int statusOf(const HttpRequest& r) {
  try {
    parseSparqlRequest(r, false);
  } catch (const ProtocolError& e) {
    return e.status;
  }
  return 200;
}
}  // namespace

TEST(Form, DecodesPlusAndPercentAndKeepsRepeats) {
  auto ps = parseForm("query=SELECT+%3Fs%20WHERE&x&named-graph-uri=a&named-graph-uri=b");
  ASSERT_EQ(ps.size(), 4u);
  EXPECT_EQ(ps[0].second, "SELECT ?s WHERE");
  EXPECT_EQ(ps[1].first, "x");
  EXPECT_EQ(ps[3].second, "b");
  EXPECT_THROW(parseForm("q=%zz"), ProtocolError);
  EXPECT_THROW(parseForm("q=%4"), ProtocolError);
}

TEST(MediaType, StripsParametersAndCase) {
  EXPECT_EQ(mediaTypeOf(" Application/SPARQL-Query ; charset=UTF-8"), "application/sparql-query");
  EXPECT_EQ(mediaTypeOf(""), "");
}

TEST(SparqlRequest, GetQueryWithDataset) {
  auto req = parseSparqlRequest(
      make("GET", "query=ASK%7B%7D&default-graph-uri=http%3A%2F%2Fa&named-graph-uri=http://b"),
      false);
  auto* q = std::get_if<QueryRequest>(&req);
  ASSERT_NE(q, nullptr);
  EXPECT_EQ(q->text, "ASK{}");
  EXPECT_EQ(q->defaultGraphs, std::vector<std::string>{"http://a"});
  EXPECT_EQ(q->namedGraphs, std::vector<std::string>{"http://b"});
  EXPECT_EQ(q->accept, "text/csv");
  EXPECT_FALSE(q->unionDefaultGraph);
}

TEST(SparqlRequest, UnionDefaultGraphByFlagOrParameter) {
  auto a = parseSparqlRequest(make("GET", "query=ASK{}"), true);
  EXPECT_TRUE(std::get<QueryRequest>(a).unionDefaultGraph);
  auto b = parseSparqlRequest(make("GET", "query=ASK{}&union-default-graph=true"), false);
  EXPECT_TRUE(std::get<QueryRequest>(b).unionDefaultGraph);
  auto c = parseSparqlRequest(make("GET", "query=ASK{}&union-default-graph=false"), true);
  EXPECT_FALSE(std::get<QueryRequest>(c).unionDefaultGraph);
}

TEST(SparqlRequest, GetWithoutQueryIsServiceDescription) {
  auto req = parseSparqlRequest(make("GET", ""), false);
  EXPECT_TRUE(std::holds_alternative<ServiceDescriptionRequest>(req));
}

TEST(SparqlRequest, PostFormQueryAndUpdate) {
  auto q = parseSparqlRequest(
      make("POST", "", "application/x-www-form-urlencoded", "query=ASK%7B%7D"), false);
  EXPECT_EQ(std::get<QueryRequest>(q).text, "ASK{}");
  auto u = parseSparqlRequest(make("POST", "", "application/x-www-form-urlencoded; charset=UTF-8",
                                   "update=CLEAR+ALL&using-graph-uri=http://g"),
                              false);
  EXPECT_EQ(std::get<UpdateRequest>(u).text, "CLEAR ALL");
  EXPECT_EQ(std::get<UpdateRequest>(u).usingGraphs, std::vector<std::string>{"http://g"});
}

TEST(SparqlRequest, PostDirect) {
  auto q = parseSparqlRequest(
      make("POST", "named-graph-uri=http://n", "application/sparql-query", "ASK {}"), false);
  EXPECT_EQ(std::get<QueryRequest>(q).text, "ASK {}");
  EXPECT_EQ(std::get<QueryRequest>(q).namedGraphs.size(), 1u);
  auto u = parseSparqlRequest(
      make("POST", "using-named-graph-uri=http://n", "application/sparql-update", "CLEAR ALL"),
      false);
  EXPECT_EQ(std::get<UpdateRequest>(u).usingNamedGraphs.size(), 1u);
}

TEST(SparqlRequest, Refusals) {
  EXPECT_EQ(statusOf(make("PUT", "query=ASK{}")), 405);
  EXPECT_EQ(statusOf(make("DELETE", "")), 405);
  EXPECT_EQ(statusOf(make("POST", "", "text/plain", "ASK{}")), 415);
  EXPECT_EQ(statusOf(make("POST", "", "", "ASK{}")), 415);
  EXPECT_EQ(statusOf(make("GET", "query=a&query=b")), 400);
  EXPECT_EQ(statusOf(make("GET", "update=CLEAR+ALL")), 400);
  EXPECT_EQ(statusOf(make("POST", "", "application/x-www-form-urlencoded", "query=a&update=b")),
            400);
  EXPECT_EQ(statusOf(make("POST", "", "application/x-www-form-urlencoded", "nothing=1")), 400);
  EXPECT_EQ(statusOf(make("GET", "query=ASK{}&default-graph-uri=not%20an%20iri")), 400);
  EXPECT_EQ(statusOf(make("GET", "query=ASK{}&using-graph-uri=http://g")), 400);
  EXPECT_EQ(statusOf(make("POST", "default-graph-uri=http://g", "application/sparql-update",
                          "CLEAR ALL")),
            400);
  EXPECT_EQ(statusOf(make("POST", "query=ASK{}", "application/sparql-query", "ASK{}")), 400);
}

TEST(SparqlRequest, MethodNotAllowedCarriesAllow) {
  try {
    parseSparqlRequest(make("PATCH", ""), false);
    FAIL();
  } catch (const ProtocolError& e) {
    ASSERT_EQ(e.headers.size(), 1u);
    EXPECT_EQ(e.headers[0].first, "Allow");
  }
}

TEST(GraphStoreRequest, TargetsAndMethods) {
  HttpRequest r =
      make("PUT", "graph=http%3A%2F%2Fex%2Fg", "text/turtle; charset=utf-8", "<a> <b> <c> .");
  r.path = "/data";
  auto g = parseGraphStoreRequest(r);
  EXPECT_EQ(g.method, GraphStoreRequest::Method::Put);
  EXPECT_EQ(g.graph, std::optional<std::string>("http://ex/g"));
  EXPECT_EQ(g.contentType, "text/turtle");
  EXPECT_TRUE(g.isWrite());
  r.method = "HEAD";
  r.query = "default";
  auto d = parseGraphStoreRequest(r);
  EXPECT_FALSE(d.graph);
  EXPECT_FALSE(d.isWrite());
  auto status = [&](std::string method, std::string query) {
    HttpRequest x = r;
    x.method = std::move(method);
    x.query = std::move(query);
    try {
      parseGraphStoreRequest(x);
    } catch (const ProtocolError& e) {
      return e.status;
    }
    return 200;
  };
  EXPECT_EQ(status("GET", ""), 400);
  EXPECT_EQ(status("GET", "default&graph=http://a"), 400);
  EXPECT_EQ(status("GET", "graph=relative"), 400);
  EXPECT_EQ(status("PATCH", "default"), 405);
  EXPECT_EQ(status("DELETE", "graph=http://a"), 200);
}

TEST(GraphStoreRequest, MultipartBodiesArePostOnly) {
  HttpRequest r = make("POST", "graph=http%3A%2F%2Fex%2Fg", "multipart/form-data; boundary=x", "");
  r.path = "/data";
  r.parts.push_back({"a.ttl", "a.ttl", "text/turtle", "<a> <b> <c> ."});
  r.parts.push_back({"b", "b.nt", "", "<a> <b> <d> ."});
  auto g = parseGraphStoreRequest(r);
  EXPECT_EQ(g.contentType, "multipart/form-data");
  ASSERT_EQ(g.parts.size(), 2u);
  EXPECT_EQ(g.parts[1].filename, "b.nt");
  auto status = [](HttpRequest x) {
    try {
      parseGraphStoreRequest(x);
    } catch (const ProtocolError& e) {
      return e.status;
    }
    return 200;
  };
  HttpRequest put = r;
  put.method = "PUT";
  EXPECT_EQ(status(put), 415);
  HttpRequest empty = r;
  empty.parts.clear();
  EXPECT_EQ(status(empty), 400);
}

TEST(Auth, BearerToken) {
  HttpRequest r;
  EXPECT_FALSE(bearerToken(r));
  r.headers.emplace_back("authorization", "Basic abc");
  EXPECT_FALSE(bearerToken(r));
  r.headers[0].second = "bearer  s3cret ";
  EXPECT_EQ(bearerToken(r), std::optional<std::string>("s3cret"));
}
