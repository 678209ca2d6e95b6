// SPDX-License-Identifier: MIT
// HTTP requests as plain values, parsed into SPARQL Protocol and Graph Store Protocol
// operations before anything runs, so protocol handling is testable without sockets.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace rkg::server {

/// One part of a multipart/form-data body (Graph Store Protocol 5.5: a POST may carry several
/// RDF documents, each with its own media type).
struct BodyPart {
  std::string name;
  std::string filename;
  std::string contentType;  ///< as sent (may be empty)
  std::string content;
};

/// A request as received: what the protocol parsers read. Header names are lower-case.
struct HttpRequest {
  std::string method;
  std::string path;   ///< without the query string
  std::string query;  ///< the raw query string after '?', still percent-encoded
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;
  /// The parts of a multipart/form-data body (then `body` is empty: httplib parses them).
  std::vector<BodyPart> parts;

  /// The first value of header `name` (lower-case), or "".
  std::string header(std::string_view name) const;
};

/// A request the protocol layer refuses, with the HTTP status to answer and extra headers
/// (e.g. Allow for a 405).
class ProtocolError : public std::runtime_error {
 public:
  ProtocolError(int status, const std::string& message,
                std::vector<std::pair<std::string, std::string>> headers = {})
      : std::runtime_error(message), status(status), headers(std::move(headers)) {}
  int status;
  std::vector<std::pair<std::string, std::string>> headers;
};

using Params = std::vector<std::pair<std::string, std::string>>;

/// Decodes application/x-www-form-urlencoded text ('+' is a space, %XX a byte).
/// Throws ProtocolError 400 on a malformed escape.
Params parseForm(std::string_view text);
/// The media type of a Content-Type value, lower-cased, without parameters.
std::string mediaTypeOf(std::string_view contentType);

/// A SPARQL query with its protocol dataset.
struct QueryRequest {
  std::string text;
  /// The request's own URL (http://Host/path): relative IRIs in the text resolve against it.
  std::string baseIri;
  std::vector<std::string> defaultGraphs;  ///< default-graph-uri
  std::vector<std::string> namedGraphs;    ///< named-graph-uri
  /// The default graph is the union of all graphs (flag or `union-default-graph=true`).
  bool unionDefaultGraph = false;
  std::string accept;  ///< the Accept header
  /// A `format` parameter (json, xml, csv, tsv, nt, ttl, nq, trig or a media type), which
  /// takes precedence over Accept when it names a format of the answer (for browsers and
  /// curl one-liners).
  std::string format;
};

/// A SPARQL update request with its protocol dataset.
struct UpdateRequest {
  std::string text;
  std::string baseIri;                        ///< as in QueryRequest
  std::vector<std::string> usingGraphs;       ///< using-graph-uri
  std::vector<std::string> usingNamedGraphs;  ///< using-named-graph-uri
};

/// GET /sparql without a query: the service description.
struct ServiceDescriptionRequest {
  std::string accept;
};

using SparqlRequest = std::variant<QueryRequest, UpdateRequest, ServiceDescriptionRequest>;

/// Parses a request to the SPARQL endpoint (SPARQL 1.1 Protocol §2): GET with ?query=, POST
/// form-encoded with query= or update=, POST application/sparql-query or
/// application/sparql-update. Throws ProtocolError: 405 for other methods, 415 for other
/// POST bodies or a charset other than UTF-8, 400 for missing, repeated or conflicting
/// parameters.
SparqlRequest parseSparqlRequest(const HttpRequest& request, bool unionDefaultGraph);

/// A Graph Store Protocol operation on /data.
struct GraphStoreRequest {
  enum class Method { Get, Head, Put, Post, Delete };
  Method method = Method::Get;
  /// The target graph IRI; nullopt is the default graph (?default).
  std::optional<std::string> graph;
  /// POST to /data itself: the server names a new graph (returned in Location).
  bool createGraph = false;
  /// The request's own URL (http://Host/path); new graphs are named below it.
  std::string requestIri;
  std::string contentType;  ///< media type of the body (PUT/POST)
  std::string accept;
  std::string body;
  /// A POST of multipart/form-data: its documents, added to the graph together (contentType
  /// is then "multipart/form-data" and body empty).
  std::vector<BodyPart> parts;
  bool isWrite() const {
    return method == Method::Put || method == Method::Post || method == Method::Delete;
  }
};

/// Parses a request to /data: exactly one of ?graph=IRI (absolute) or ?default, or neither
/// for a POST that creates a new graph. Throws
/// ProtocolError: 405 with Allow for other methods, 400 for a bad target or a multipart body
/// without parts, 415 for a multipart body to another method than POST.
GraphStoreRequest parseGraphStoreRequest(const HttpRequest& request);

/// The bearer token of an Authorization header, or nullopt.
std::optional<std::string> bearerToken(const HttpRequest& request);

}  // namespace rkg::server
