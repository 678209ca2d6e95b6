// SPDX-License-Identifier: MIT
// SPARQL 1.1 Protocol and Graph Store Protocol request parsing.
#include "server/protocol.h"

#include <algorithm>
#include <cctype>

#include "storage/iri.h"

namespace rkg::server {
namespace {

/// http://Host/path, or "" without a Host header.
std::string requestIri(const HttpRequest& r) {
  std::string host = r.header("host");
  return host.empty() ? std::string() : "http://" + host + r.path;
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string decode(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '+') {
      out += ' ';
    } else if (s[i] == '%') {
      int hi = i + 1 < s.size() ? hexValue(s[i + 1]) : -1;
      int lo = i + 2 < s.size() ? hexValue(s[i + 2]) : -1;
      if (hi < 0 || lo < 0) throw ProtocolError(400, "malformed percent-escape in the request");
      out += static_cast<char>(hi * 16 + lo);
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

std::vector<std::string> all(const Params& ps, std::string_view name) {
  std::vector<std::string> v;
  for (const auto& [k, val] : ps)
    if (k == name) v.push_back(val);
  return v;
}

/// The single value of `name`, nullopt if absent; 400 if given twice.
std::optional<std::string> single(const Params& ps, std::string_view name) {
  auto v = all(ps, name);
  if (v.size() > 1)
    throw ProtocolError(400, "parameter '" + std::string(name) + "' given more than once");
  if (v.empty()) return std::nullopt;
  return v.front();
}

bool isTrue(const std::optional<std::string>& v) {
  return v && (*v == "true" || *v == "1" || *v == "yes" || v->empty());
}

void checkIris(const std::vector<std::string>& iris, std::string_view param) {
  for (const auto& i : iris)
    if (!storage::isAbsoluteIri(i))
      throw ProtocolError(400, std::string(param) + ": '" + i + "' is not an absolute IRI");
}

const std::vector<std::pair<std::string, std::string>> kAllowSparql{{"Allow", "GET, POST"}};

QueryRequest queryFrom(std::string text, const Params& ps, const HttpRequest& r,
                       bool unionDefault) {
  QueryRequest q;
  q.text = std::move(text);
  q.defaultGraphs = all(ps, "default-graph-uri");
  q.namedGraphs = all(ps, "named-graph-uri");
  checkIris(q.defaultGraphs, "default-graph-uri");
  checkIris(q.namedGraphs, "named-graph-uri");
  if (!all(ps, "using-graph-uri").empty() || !all(ps, "using-named-graph-uri").empty())
    throw ProtocolError(400, "using-graph-uri and using-named-graph-uri belong to updates");
  auto u = single(ps, "union-default-graph");
  q.unionDefaultGraph = u ? isTrue(u) : unionDefault;
  q.accept = r.header("accept");
  // Clients such as SPARQLWrapper repeat `format` (and add output=, results=): the first wins.
  if (auto f = all(ps, "format"); !f.empty()) q.format = f.front();
  return q;
}

UpdateRequest updateFrom(std::string text, const Params& ps, const HttpRequest& r) {
  UpdateRequest u;
  u.text = std::move(text);
  u.baseIri = requestIri(r);
  u.usingGraphs = all(ps, "using-graph-uri");
  u.usingNamedGraphs = all(ps, "using-named-graph-uri");
  checkIris(u.usingGraphs, "using-graph-uri");
  checkIris(u.usingNamedGraphs, "using-named-graph-uri");
  if (!all(ps, "default-graph-uri").empty() || !all(ps, "named-graph-uri").empty())
    throw ProtocolError(400, "default-graph-uri and named-graph-uri belong to queries");
  return u;
}

}  // namespace

std::string HttpRequest::header(std::string_view name) const {
  for (const auto& [k, v] : headers)
    if (k == name) return v;
  return {};
}

Params parseForm(std::string_view text) {
  Params ps;
  while (!text.empty()) {
    auto amp = text.find('&');
    std::string_view pair = text.substr(0, amp);
    text = amp == std::string_view::npos ? std::string_view{} : text.substr(amp + 1);
    if (pair.empty()) continue;
    auto eq = pair.find('=');
    if (eq == std::string_view::npos)
      ps.emplace_back(decode(pair), "");
    else
      ps.emplace_back(decode(pair.substr(0, eq)), decode(pair.substr(eq + 1)));
  }
  return ps;
}

std::string mediaTypeOf(std::string_view contentType) {
  std::string t(contentType.substr(0, contentType.find(';')));
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.pop_back();
  std::size_t b = 0;
  while (b < t.size() && std::isspace(static_cast<unsigned char>(t[b]))) ++b;
  t.erase(0, b);
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  return t;
}

SparqlRequest parseSparqlRequest(const HttpRequest& r, bool unionDefault) {
  Params url = parseForm(r.query);
  if (r.method == "GET" || r.method == "HEAD") {
    if (single(url, "update")) throw ProtocolError(400, "updates must be sent with POST");
    auto q = single(url, "query");
    if (!q) return ServiceDescriptionRequest{r.header("accept")};
    return queryFrom(std::move(*q), url, r, unionDefault);
  }
  if (r.method != "POST")
    throw ProtocolError(405, "the SPARQL endpoint takes GET and POST", kAllowSparql);
  std::string type = mediaTypeOf(r.header("content-type"));
  std::string full = r.header("content-type");
  std::transform(full.begin(), full.end(), full.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (auto cs = full.find("charset="); cs != std::string::npos) {
    std::string charset = full.substr(cs + 8, full.find(';', cs) - cs - 8);
    std::erase(charset, '"');
    std::erase(charset, ' ');
    if (charset != "utf-8" && charset != "utf8")
      throw ProtocolError(415, "SPARQL requests must be UTF-8, not " + charset);
  }
  if (type == "application/x-www-form-urlencoded") {
    Params ps = parseForm(r.body);
    ps.insert(ps.end(), url.begin(), url.end());
    auto q = single(ps, "query");
    auto u = single(ps, "update");
    if (q && u) throw ProtocolError(400, "a request has either a query or an update, not both");
    if (q) return queryFrom(std::move(*q), ps, r, unionDefault);
    if (u) return updateFrom(std::move(*u), ps, r);
    throw ProtocolError(400, "the form has neither a 'query' nor an 'update' parameter");
  }
  if (type == "application/sparql-query") {
    if (single(url, "query")) throw ProtocolError(400, "query given both in the URL and the body");
    return queryFrom(r.body, url, r, unionDefault);
  }
  if (type == "application/sparql-update") {
    if (single(url, "update"))
      throw ProtocolError(400, "update given both in the URL and the body");
    return updateFrom(r.body, url, r);
  }
  throw ProtocolError(415, type.empty() ? "a POST needs a Content-Type"
                                        : "unsupported Content-Type '" + type +
                                              "' (use application/sparql-query, "
                                              "application/sparql-update or a form)");
}

GraphStoreRequest parseGraphStoreRequest(const HttpRequest& r) {
  static const std::vector<std::pair<std::string, std::string>> allow{
      {"Allow", "GET, HEAD, PUT, POST, DELETE"}};
  GraphStoreRequest g;
  if (r.method == "GET")
    g.method = GraphStoreRequest::Method::Get;
  else if (r.method == "HEAD")
    g.method = GraphStoreRequest::Method::Head;
  else if (r.method == "PUT")
    g.method = GraphStoreRequest::Method::Put;
  else if (r.method == "POST")
    g.method = GraphStoreRequest::Method::Post;
  else if (r.method == "DELETE")
    g.method = GraphStoreRequest::Method::Delete;
  else
    throw ProtocolError(405, "the graph store takes GET, HEAD, PUT, POST and DELETE", allow);
  Params url = parseForm(r.query);
  auto graph = single(url, "graph");
  bool dflt =
      std::any_of(url.begin(), url.end(), [](const auto& p) { return p.first == "default"; });
  if (graph && dflt) throw ProtocolError(400, "give either ?graph=IRI or ?default, not both");
  if (!graph && !dflt && g.method != GraphStoreRequest::Method::Post)
    throw ProtocolError(400, "name the graph: ?graph=IRI or ?default");
  g.createGraph = !graph && !dflt;
  g.requestIri = requestIri(r);
  if (graph && !storage::isAbsoluteIri(*graph))
    throw ProtocolError(400, "graph: '" + *graph + "' is not an absolute IRI");
  g.graph = graph;
  g.contentType = mediaTypeOf(r.header("content-type"));
  g.accept = r.header("accept");
  g.body = r.body;
  if (g.contentType == "multipart/form-data") {
    if (g.method != GraphStoreRequest::Method::Post)
      throw ProtocolError(415,
                          "a multipart/form-data body is taken by POST only (Graph Store "
                          "Protocol 5.5); PUT one RDF document");
    if (r.parts.empty()) throw ProtocolError(400, "a multipart/form-data body without parts");
    g.parts = r.parts;
  }
  return g;
}

std::optional<std::string> bearerToken(const HttpRequest& r) {
  std::string h = r.header("authorization");
  if (h.size() < 7) return std::nullopt;
  std::string scheme = h.substr(0, 7);
  std::transform(scheme.begin(), scheme.end(), scheme.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (scheme != "bearer ") return std::nullopt;
  std::string t = h.substr(7);
  while (!t.empty() && t.front() == ' ') t.erase(0, 1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.pop_back();
  if (t.empty()) return std::nullopt;
  return t;
}

}  // namespace rkg::server
