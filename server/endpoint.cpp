// SPDX-License-Identifier: MIT
// The SPARQL Protocol, Graph Store Protocol, health and metrics routes.
#include "server/endpoint.h"

#include <openssl/crypto.h>
#include <openssl/sha.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <unordered_map>
#include <variant>

#include "query/parse/parser.h"
#include "query/update/update.h"
#include "server/detail/query_scheduler.h"
#include "server/negotiation.h"
#include "storage/rdf_syntax.h"
#include "storage/rdf_writer.h"

namespace rkg::server {
namespace {

using storage::Term;

std::string sha256(std::string_view text) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256(reinterpret_cast<const unsigned char*>(text.data()), text.size(), digest);
  return std::string(reinterpret_cast<const char*>(digest), sizeof digest);
}

struct ParsedQuad {
  Term s, p, o;
};

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;  // clang before 17 deduces no aggregate template arguments

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Endpoint::Endpoint(const ServerConfig& config, storage::QuadStore& store,
                   storage::WriterQueue& writer, QueryService& queries,
                   query::update::PatternEvaluator* evaluator, std::vector<std::string> tokens,
                   Metrics& metrics)
    : config_(config),
      store_(store),
      writer_(writer),
      queries_(queries),
      evaluator_(evaluator),
      metrics_(metrics),
      scheduler_(
          std::make_unique<detail::QueryScheduler>(config, writer, metrics, threadPolicy(config))) {
  for (const auto& t : tokens) tokenDigests_.push_back(sha256(t));
}

Endpoint::~Endpoint() = default;

void Endpoint::authorizeWrite(const HttpRequest& request) const {
  if (config_.readOnly) throw ProtocolError(403, "the server is read-only");
  if (tokenDigests_.empty()) return;
  auto token = bearerToken(request);
  if (!token)
    throw ProtocolError(401, "this route needs a bearer token",
                        {{"WWW-Authenticate", "Bearer realm=\"rkg\""}});
  const std::string digest = sha256(*token);
  bool accepted = false;
  for (const auto& d : tokenDigests_)  // every digest compared, in time independent of bytes
    accepted |= CRYPTO_memcmp(d.data(), digest.data(), digest.size()) == 0;
  if (!accepted) throw ProtocolError(403, "the bearer token is not accepted");
}

std::string Endpoint::freshBlankPrefix() {
  static std::atomic<std::uint64_t> counter{0};
  static const std::uint64_t seed =
      std::random_device{}() ^
      static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  char buf[48];
  std::snprintf(buf, sizeof buf, "b%llx%llx_",
                static_cast<unsigned long long>(seed & 0xffffffffffULL),
                static_cast<unsigned long long>(++counter));
  return buf;
}

Reply Endpoint::sparql(const HttpRequest& http, Clock::time_point received) {
  Metrics::Kind kind = Metrics::Other;
  Reply reply;
  try {
    reply = std::visit(
        Overloaded{[&](const QueryRequest& q) {
                     kind = Metrics::Query;
                     return query(q, received);
                   },
                   [&](const UpdateRequest& u) {
                     kind = Metrics::Update;
                     return update(http, u);
                   },
                   [&](const ServiceDescriptionRequest& s) { return serviceDescription(http, s); }},
        parseSparqlRequest(http, config_.unionDefaultGraph));
  } catch (...) {
    reply = errorReply(std::current_exception());
  }
  metrics_.record(kind, reply.status, secondsSince(received));
  return reply;
}

Reply Endpoint::query(const QueryRequest& request, Clock::time_point received) {
  detail::QueryRun run;
  run.key = detail::queryKey(request);
  const std::optional<AnswerKind> cheap = scheduler_->cheapKind(run.key);
  run.prepared = cheap ? queries_.prepareKnown(request, *cheap) : queries_.prepare(request);
  run.format = negotiateAnswer(run.prepared->kind(), request.accept, request.format);
  admitQuery();
  if (config_.queryTimeoutMs > 0)
    run.limits.deadline = received + std::chrono::milliseconds(config_.queryTimeoutMs);
  run.limits.maxRows = config_.maxResultRows;
  run.limits.services = &services_;
  return scheduler_->run(std::move(run));
}

void Endpoint::admitQuery() {
  if (metrics_.queriesRunning.load() < config_.maxConcurrentQueries) return;
  ++metrics_.rejectedBusy;
  throw ProtocolError(503, "too many queries at once; retry later",
                      {{"Retry-After", std::to_string(config_.retryAfterSeconds)}});
}

Reply Endpoint::update(const HttpRequest& http, const UpdateRequest& request) {
  authorizeWrite(http);
  query::parse::Options po;
  po.baseIri = request.baseIri;
  po.maxDepth = config_.maxQueryDepth;
  auto parsed = query::parse::parseUpdate(request.text, po);
  if (!request.usingGraphs.empty() || !request.usingNamedGraphs.empty())
    for (const auto& op : parsed.operations)  // SPARQL 1.1 Protocol 2.2.3: a malformed request
      if (const auto* m = std::get_if<query::ast::Modify>(&op.v);
          m && (m->with || !m->usingClauses.empty()))
        throw ProtocolError(400,
                            "using-graph-uri and using-named-graph-uri cannot be combined "
                            "with USING or WITH in the update");
  query::update::UpdateOptions options;
  options.loadDir = config_.loadDir;
  options.usingGraphs = request.usingGraphs;
  options.usingNamedGraphs = request.usingNamedGraphs;
  options.blankPrefix = freshBlankPrefix();
  options.evaluator = evaluator_;
  query::update::UpdateResult result;
  writer_.run(
      [&](storage::WriteTxn& txn) { result = query::update::execute(txn, parsed, options); });
  return jsonReply(200, nlohmann::json{{"operations", result.operations},
                                       {"inserted", result.inserted},
                                       {"deleted", result.deleted}}
                            .dump());
}

Reply Endpoint::serviceDescription(const HttpRequest& http, const ServiceDescriptionRequest&) {
  std::string host = http.header("host");
  if (host.empty()) host = config_.bind + ":" + std::to_string(config_.port);
  std::string ttl =
      "@prefix sd: <http://www.w3.org/ns/sparql-service-description#> .\n"
      "@prefix fmt: <http://www.w3.org/ns/formats/> .\n\n"
      "[] a sd:Service ;\n"
      "  sd:endpoint <http://" +
      host +
      "/sparql> ;\n"
      "  sd:supportedLanguage sd:SPARQL11Query, sd:SPARQL11Update ;\n"
      "  sd:resultFormat fmt:SPARQL_Results_JSON, fmt:SPARQL_Results_XML, fmt:SPARQL_Results_CSV,\n"
      "    fmt:SPARQL_Results_TSV, fmt:N-Triples, fmt:Turtle, fmt:N-Quads, fmt:TriG ;\n"
      "  sd:inputFormat fmt:N-Triples, fmt:Turtle, fmt:N-Quads, fmt:TriG ;\n";
  if (config_.unionDefaultGraph) ttl += "  sd:feature sd:UnionDefaultGraph ;\n";
  ttl += "  sd:defaultDataset [ a sd:Dataset ; sd:defaultGraph [ a sd:Graph ] ] .\n";
  Reply r;
  r.contentType = "text/turtle; charset=utf-8";
  r.body = std::move(ttl);
  return r;
}

Reply Endpoint::graphStore(const HttpRequest& http) {
  auto start = std::chrono::steady_clock::now();
  Metrics::Kind kind = Metrics::GraphRead;
  Reply reply;
  try {
    GraphStoreRequest req = parseGraphStoreRequest(http);
    if (req.isWrite()) {
      kind = Metrics::GraphWrite;
      authorizeWrite(http);
      reply = graphWrite(req);
    } else {
      reply = graphRead(req);
    }
  } catch (...) {
    reply = errorReply(std::current_exception());
  }
  metrics_.record(kind, reply.status, secondsSince(start));
  return reply;
}

Reply Endpoint::graphRead(const GraphStoreRequest& req) {
  const auto syntax =
      std::get<storage::RdfSyntax>(negotiateAnswer(AnswerKind::Graph, req.accept).format);
  auto snapshot = std::make_shared<storage::WriterQueue::Read>(writer_.read());
  storage::TermId g = storage::kDefaultGraph;
  if (req.graph) {
    auto id = (*snapshot)->lookup(Term::iri(*req.graph));
    if (!id || !(*snapshot)->graphExists(*id))
      throw ProtocolError(404, "no graph <" + *req.graph + ">");
    g = *id;
  }
  Reply r;
  r.contentType = std::string(storage::mediaType(syntax));
  if (req.method == GraphStoreRequest::Method::Head) return r;
  std::optional<Term> graphTerm;
  if (req.graph) graphTerm = Term::iri(*req.graph);
  r.stream = [snapshot, g, syntax, graphTerm](const Reply::Write& write) {
    bool gone = false;  // the client went away: stop reading the store
    storage::RdfWriter out(syntax, [&](std::string_view c) { gone = gone || !write(c); });
    storage::QuadPattern pat;
    pat.g = g;
    auto cursor = (*snapshot)->scan(pat);
    std::unordered_map<storage::TermId, Term> cache;
    auto term = [&](storage::TermId id) -> const Term& {
      auto it = cache.find(id);
      if (it == cache.end()) {
        if (cache.size() > 100000) cache.clear();
        it = cache.emplace(id, (*snapshot)->decode(id)).first;
      }
      return it->second;
    };
    for (storage::Quad q; !gone && cursor.next(q);) {
      Term s = term(q.s), p = term(q.p), o = term(q.o);
      out.write(s.view(), p.view(), o.view(), graphTerm ? graphTerm->view() : storage::TermView{});
    }
    if (!gone) out.finish();
  };
  return r;
}

Reply Endpoint::graphWrite(const GraphStoreRequest& request) {
  using M = GraphStoreRequest::Method;
  GraphStoreRequest req = request;
  if (req.createGraph) {  // POST to the graph store itself: a graph with a fresh name
    std::string base = req.requestIri.empty() ? "http://localhost/data" : req.requestIri;
    std::string id = freshBlankPrefix();
    id.pop_back();
    req.graph = base + (base.back() == '/' ? "" : "/") + id;
  }
  std::vector<ParsedQuad> quads;
  // One document, or each part of a multipart POST (its own blank nodes, its own syntax: its
  // Content-Type, else its file name's extension).
  auto parse = [&](const std::string& body, storage::RdfSyntax syntax) {
    storage::ParseOptions po;
    po.syntax = syntax;
    po.baseIri = req.graph.value_or("http://localhost/data");
    po.blankPrefix = freshBlankPrefix();
    storage::parseString(
        body, po,
        [&](const storage::TermView& s, const storage::TermView& p, const storage::TermView& o,
            const storage::TermView&) {
          quads.push_back({Term::fromView(s), Term::fromView(p), Term::fromView(o)});
        });
  };
  if (req.method != M::Delete && req.parts.empty()) parse(req.body, bodySyntax(req.contentType));
  for (const auto& part : req.parts) {
    const std::string media = mediaTypeOf(part.contentType);
    const bool untyped = media.empty() || media == "application/octet-stream";
    const auto byName = storage::syntaxFromExtension(part.filename);
    if (untyped && !byName)
      throw ProtocolError(415, "multipart part '" + part.name +
                                   "' has neither an RDF Content-Type nor a file name ending "
                                   "in .ttl, .nt, .nq or .trig");
    parse(part.content, untyped ? *byName : bodySyntax(media));
  }
  bool created = false, missing = false;
  writer_.run([&](storage::WriteTxn& txn) {
    created = missing = false;
    storage::TermId g = storage::kDefaultGraph;
    if (req.graph) {
      auto id = txn.lookup(Term::iri(*req.graph));
      bool exists = id && txn.graphExists(*id);
      if (req.method == M::Delete) {
        if (!exists) {
          missing = true;
          return;
        }
        txn.clearGraph(*id, true);
        return;
      }
      g = id ? *id : txn.intern(Term::iri(*req.graph));
      created = !exists;
      if (created) txn.createGraph(g);
    }
    if (req.method == M::Delete) {
      txn.clearGraph(g, false);
      return;
    }
    if (req.method == M::Put) txn.clearGraph(g, false);
    for (const auto& q : quads)
      txn.insert(storage::Quad{txn.intern(q.s), txn.intern(q.p), txn.intern(q.o), g});
  });
  if (missing) throw ProtocolError(404, "no graph <" + *req.graph + ">");
  Reply r;
  r.status = created ? 201 : 204;
  if (req.createGraph) r.headers.emplace_back("Location", *req.graph);
  return r;
}

Reply Endpoint::health() {
  try {
    auto txn = store_.read();
    (void)txn.count(storage::QuadPattern{}, 1);
    std::string body = R"({"status":"ok")";
    for (const auto& [name, part] : healthParts_) body += ",\"" + name + "\":" + part();
    return jsonReply(200, body + "}");
  } catch (...) {
    return errorReply(503, "the store does not answer");
  }
}

Reply Endpoint::stats() {
  storage::StoreStats s = store_.read().stats();
  return jsonReply(200, nlohmann::json{{"quads", s.quads},
                                       {"terms", s.terms},
                                       {"namedGraphs", s.namedGraphs},
                                       {"fileBytes", s.fileBytes},
                                       {"pageSize", s.pageSize}}
                            .dump());
}

Reply Endpoint::metrics() {
  std::string out = metrics_.render();
  storage::WriterQueue::Stats w = writer_.stats();
  auto counter = [&](const char* name, const char* help, std::uint64_t v,
                     const char* type = "counter") {
    out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " " + type + "\n" +
           name + " " + std::to_string(v) + "\n";
  };
  counter("rkg_writes_total", "Writes committed through the writer queue.", w.writes);
  counter("rkg_writes_failed_total", "Writes that failed (no effect).", w.failed);
  counter("rkg_commits_total", "Transactions committed (group commit).", w.commits);
  counter("rkg_write_queue_length", "Writes waiting for the writer.", w.queued, "gauge");
  std::error_code ec;
  std::uint64_t bytes = 0;
  for (const char* suffix : {"", "-wal"}) {
    auto n = std::filesystem::file_size(store_.path() + suffix, ec);
    if (!ec) bytes += n;
  }
  counter("rkg_store_bytes", "Size of the store file and its write-ahead log.", bytes, "gauge");
  storage::CheckpointStats ck = store_.checkpointStats();
  counter("rkg_wal_pages", "Pages in the write-ahead log at the last commit.", ck.lastLogPages,
          "gauge");
  counter("rkg_checkpoints_total", "Background WAL checkpoints.", ck.runs);
  counter("rkg_checkpoint_restarts_total",
          "Background checkpoints that copied the whole log (holding the writer briefly).",
          ck.restarts);
  counter("rkg_checkpoints_inline_total",
          "WAL checkpoints a commit had to run itself (background behind).", ck.inlineRuns);
  const storage::WriterQueue::GateStats gate = writer_.gateStats();
  counter("rkg_wal_gate_closes_total",
          "Times new queries were held back so that the write-ahead log could restart.",
          gate.closes);
  counter("rkg_wal_gate_restarts_total", "Times the log was copied back whole and restarted.",
          gate.restarts);
  counter("rkg_wal_gate_timeouts_total",
          "Times the gate opened again because a query ran past its patience.", gate.timeouts);
  out +=
      "# HELP rkg_wal_gate_paused_seconds_total Time new queries were held back.\n"
      "# TYPE rkg_wal_gate_paused_seconds_total counter\nrkg_wal_gate_paused_seconds_total " +
      std::to_string(gate.pausedSeconds) + "\n";
  if (!metrics_.hasFamily("rkg_executor_running"))
    counter("rkg_executor_running", "1 while the task executor runs a task (not wired: 0).", 0,
            "gauge");
  Reply r;
  r.contentType = "text/plain; version=0.0.4";
  r.body = std::move(out);
  return r;
}

}  // namespace rkg::server
