// SPDX-License-Identifier: MIT
// The SPARQL Protocol, Graph Store Protocol, health and metrics routes.
#include "server/endpoint.h"

#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "query/eval/context.h"
#include "query/parse/parser.h"
#include "query/results/format.h"
#include "query/update/update.h"
#include "server/detail/cheap_queries.h"
#include "server/detail/chunk_channel.h"
#include "server/detail/query_pool.h"
#include "storage/rdf_syntax.h"
#include "storage/rdf_writer.h"

namespace rkg::server {
namespace {

using storage::Term;

/// The niceness of query threads, above the writer's and the HTTP threads' 0: the robot's
/// event writes must keep their rate while many clients query (at 10, 32 busy query threads
/// outweighed the one writing thread about 3.5 to 1 on the CPU).
constexpr int kQueryNice = 19;

/// Answers up to this size go out whole (Content-Length, the right status even for a late
/// error); beyond, the reply streams while the query runs.
constexpr std::size_t kWholeReplyBytes = 64u << 10;

/// Thrown out of a stream when the client went away, to stop producing.
struct ClientGone {};

// A query whose last run took at most cheap-query-us of CPU (default 1 ms) runs on the HTTP
// thread, at the HTTP thread's priority: no hand-off to a query thread and back (each a
// wake-up of another thread, tens of microseconds here, and a SCHED_IDLE query thread waits
// behind any other work on its core). The bound keeps such runs too short to hold up a write.
/// An HTTP-thread run is judged by wall time (the thread's CPU clock is a system call, two
/// cost ~4 us here; the steady clock is not), which also counts time other threads had the
/// core: past this (a scheduler tick of other work on top of the CPU bound) it is forgotten,
/// and its next run, on the pool, measures its CPU time again.
constexpr std::chrono::nanoseconds kCheapWall = std::chrono::milliseconds(4);
/// An HTTP-thread run is stopped (through the query's deadline) after this long and runs
/// again on the pool: a query that was cheap and is not any more (the data grew) holds the
/// HTTP thread's priority this long at most.
constexpr std::chrono::nanoseconds kHereCap = std::chrono::milliseconds(20);

/// Thrown by an HTTP-thread run whose answer outgrows a whole reply: it runs again on the
/// pool, which streams.
struct ReplyTooLarge {};

std::chrono::nanoseconds threadCpuTime() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}

/// What the memo of cheap queries is keyed by: the text and the protocol dataset.
std::uint64_t queryKey(const QueryRequest& r) {
  std::uint64_t h = std::hash<std::string_view>{}(r.text);
  auto mix = [&h](std::uint64_t v) { h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2); };
  mix(r.unionDefaultGraph ? 1 : 2);
  for (const auto& g : r.defaultGraphs) mix(std::hash<std::string>{}(g));
  mix(3);
  for (const auto& g : r.namedGraphs) mix(std::hash<std::string>{}(g));
  return h;
}

/// Runs `prepared` on a snapshot taken now, writing the answer in `format` (solutions,
/// booleans) or `syntax` (graphs) to `sink`. The snapshot ends when this returns.
void runQuery(storage::WriterQueue& writer, PreparedQuery& prepared, const QueryLimits& limits,
              const std::optional<query::results::Format>& format,
              const std::optional<storage::RdfSyntax>& syntax,
              const query::results::ChunkSink& sink) {
  storage::WriterQueue::Read snapshot = writer.read();  // waits while the log gate is closed
  if (format) {
    auto out = query::results::makeWriter(*format, sink);
    prepared.run(*snapshot, limits, out.get(), nullptr);
  } else {
    storage::RdfWriter out(*syntax, sink);
    TripleSink triples = [&](const storage::TermView& s, const storage::TermView& p,
                             const storage::TermView& o) { out.write(s, p, o); };
    prepared.run(*snapshot, limits, nullptr, &triples);
    out.finish();
  }
}

constexpr std::string_view kRdfTypes[] = {"text/turtle", "application/n-triples",
                                          "application/n-quads", "application/trig"};

/// The RDF syntax for an Accept header (or a `format` name), nullopt for 406.
std::optional<storage::RdfSyntax> negotiateRdf(const std::string& accept,
                                               const std::string& format) {
  if (!format.empty()) {  // a format naming no RDF syntax leaves the choice to Accept
    if (auto s = storage::syntaxFromName(format)) return s;
    if (auto s = storage::syntaxFromMediaType(format)) return s;
  }
  auto t = query::results::negotiate(accept, kRdfTypes);
  if (!t) {  // text/plain is N-Triples' old media type; many tools still ask for it
    if (query::results::quality(accept, "text/plain") > 0) return storage::RdfSyntax::NTriples;
    return std::nullopt;
  }
  return storage::syntaxFromMediaType(*t);
}

/// Counts a running query for the concurrency limit; released when the reply is gone.
class QuerySlot {
 public:
  explicit QuerySlot(std::atomic<int>& running) : running_(running) { ++running_; }
  ~QuerySlot() { --running_; }
  QuerySlot(const QuerySlot&) = delete;
  QuerySlot& operator=(const QuerySlot&) = delete;

 private:
  std::atomic<int>& running_;
};

/// A query running on a pool thread. The task holds it until the query has stopped, so the
/// concurrency slot is released only then.
struct QueryJob {
  detail::ChunkChannel channel;
  std::unique_ptr<QuerySlot> slot;
};

/// The HTTP side's hold on a job: dropping it (reply sent, client gone) stops the query.
struct JobHandle {
  explicit JobHandle(std::shared_ptr<QueryJob> j) : job(std::move(j)) {}
  ~JobHandle() { job->channel.close(); }
  JobHandle(const JobHandle&) = delete;
  JobHandle& operator=(const JobHandle&) = delete;
  std::shared_ptr<QueryJob> job;
};

struct ParsedQuad {
  Term s, p, o;
  std::optional<Term> g;
};

bool constantTimeEqual(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

}  // namespace

Reply errorReply(int status, const std::string& message) {
  Reply r;
  r.status = status;
  r.contentType = "application/json";
  r.body = nlohmann::json{{"error", message}, {"status", status}}.dump(
      -1, ' ', false, nlohmann::json::error_handler_t::replace);
  return r;
}

Reply errorReply(std::exception_ptr error) {
  using query::UpdateError;
  try {
    std::rethrow_exception(error);
  } catch (const ProtocolError& e) {
    Reply r = errorReply(e.status, e.what());
    r.headers = e.headers;
    return r;
  } catch (const query::parse::ParseError& e) {
    return errorReply(400, e.what());
  } catch (const storage::SyntaxError& e) {
    return errorReply(400, "line " + std::to_string(e.line) + ", column " +
                               std::to_string(e.column) + ": " + e.what());
  } catch (const UpdateError& e) {
    return errorReply(e.kind == UpdateError::Kind::Forbidden ? 403 : 400, e.what());
  } catch (const query::NotImplemented& e) {
    return errorReply(501, e.what());
  } catch (const query::LimitExceeded& e) {
    return errorReply(400, e.what());
  } catch (const NotImplemented& e) {
    return errorReply(501, e.what());
  } catch (const QueryTimeout& e) {
    return errorReply(504, e.what());
  } catch (const storage::WriterStopped& e) {
    return errorReply(503, e.what());
  } catch (const query::eval::DeadlineExceeded& e) {
    return errorReply(504, e.what());
  } catch (const query::eval::EvaluationError& e) {
    return errorReply(400, e.what());
  } catch (const std::exception& e) {
    return errorReply(500, e.what());
  } catch (...) {
    return errorReply(500, "internal error");
  }
}

Endpoint::Endpoint(const ServerConfig& config, storage::QuadStore& store,
                   storage::WriterQueue& writer, QueryService& queries,
                   query::update::PatternEvaluator* evaluator, std::vector<std::string> tokens,
                   Metrics& metrics)
    : config_(config),
      store_(store),
      writer_(writer),
      queries_(queries),
      evaluator_(evaluator),
      tokens_(std::move(tokens)),
      metrics_(metrics),
      pool_(std::make_unique<detail::QueryPool>(
          config.queryThreads > 0
              ? config.queryThreads
              : std::max(1, static_cast<int>(std::thread::hardware_concurrency())),
          kQueryNice, !config.queryNiceOnly)),
      cheap_(std::make_unique<detail::CheapQueries>()) {
  int threads = config.queryThreads > 0
                    ? config.queryThreads
                    : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  inlineSlots_ = std::max(1, threads - 1);
}

Endpoint::~Endpoint() = default;

void Endpoint::authorizeWrite(const HttpRequest& request) const {
  if (config_.readOnly) throw ProtocolError(403, "the server is read-only");
  if (tokens_.empty()) return;
  auto token = bearerToken(request);
  if (!token)
    throw ProtocolError(401, "this route needs a bearer token",
                        {{"WWW-Authenticate", "Bearer realm=\"rkg\""}});
  for (const auto& t : tokens_)
    if (constantTimeEqual(t, *token)) return;
  throw ProtocolError(403, "the bearer token is not accepted");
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

Reply Endpoint::sparql(const HttpRequest& http) {
  auto start = std::chrono::steady_clock::now();
  Metrics::Kind kind = Metrics::Other;
  Reply reply;
  try {
    SparqlRequest req = parseSparqlRequest(http, config_.unionDefaultGraph);
    if (auto* q = std::get_if<QueryRequest>(&req)) {
      kind = Metrics::Query;
      reply = query(*q);
    } else if (auto* u = std::get_if<UpdateRequest>(&req)) {
      kind = Metrics::Update;
      reply = update(http, *u);
    } else {
      reply = serviceDescription(http, std::get<ServiceDescriptionRequest>(req));
    }
  } catch (...) {
    reply = errorReply(std::current_exception());
  }
  metrics_.record(kind, reply.status,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return reply;
}

Reply Endpoint::query(const QueryRequest& request) {
  const std::uint64_t key = queryKey(request);
  const std::optional<unsigned> known = cheap_->find(key);
  std::shared_ptr<PreparedQuery> prepared =
      known ? queries_.prepareKnown(request, static_cast<AnswerKind>(*known))
            : queries_.prepare(request);
  const AnswerKind kind = prepared->kind();
  Reply r;
  std::optional<query::results::Format> format;
  std::optional<storage::RdfSyntax> syntax;
  if (kind == AnswerKind::Graph) {
    syntax = negotiateRdf(request.accept, request.format);
    if (!syntax)
      throw ProtocolError(406,
                          "no acceptable RDF syntax (offer: Turtle, N-Triples, N-Quads, TriG)");
    r.contentType = std::string(storage::mediaType(*syntax));
  } else {
    if (!request.format.empty()) format = query::results::parseFormat(request.format);
    if (!format) format = query::results::negotiateFormat(request.accept);
    if (!format)
      throw ProtocolError(406, "no acceptable results format (offer: JSON, XML, CSV, TSV)");
    r.contentType = std::string(query::results::mediaType(*format));
    if (*format == query::results::Format::Csv || *format == query::results::Format::Tsv)
      r.contentType += "; charset=utf-8";
  }
  if (metrics_.queriesRunning.load() >= config_.maxConcurrentQueries) {
    ++metrics_.rejectedBusy;
    throw ProtocolError(503, "too many queries at once; retry later",
                        {{"Retry-After", std::to_string(config_.retryAfterSeconds)}});
  }
  QueryLimits limits;
  if (config_.queryTimeoutMs > 0)
    limits.deadline =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(config_.queryTimeoutMs);
  limits.maxRows = config_.maxResultRows;

  // A query known to be cheap runs here, past the queries waiting for a query thread (it
  // delays them by about cheap-query-us at most), at most cores - 1 at once so that one core stays
  // for writes. Its answer goes out whole; a run that outgrows that, or that took more than
  // kCheapWall, is forgotten (the first, and one stopped at kHereCap, runs again on the pool).
  if (known) {
    std::exception_ptr error;
    bool again = false;  // run again on the pool: the answer outgrew a whole reply, or the cap
    bool ran = pool_->tryRunHere(inlineSlots_, [&] {
      QuerySlot slot(metrics_.queriesRunning);
      auto start = std::chrono::steady_clock::now();
      QueryLimits here = limits;
      const bool capped = !here.deadline || *here.deadline > start + kHereCap;
      if (capped) here.deadline = start + kHereCap;
      try {
        runQuery(writer_, *prepared, here, format, syntax, [&r](std::string_view chunk) {
          if (r.body.size() + chunk.size() > kWholeReplyBytes) throw ReplyTooLarge{};
          r.body += chunk;
        });
      } catch (const ReplyTooLarge&) {
        again = true;
      } catch (const QueryTimeout&) {
        if (capped)
          again = true;  // stopped by the cap, not by the query's own deadline
        else
          error = std::current_exception();
      } catch (...) {
        error = std::current_exception();
      }
      if (again || std::chrono::steady_clock::now() - start > kCheapWall) cheap_->remove(key);
    });
    if (ran) {
      if (error) return errorReply(error);
      if (!again) {
        ++metrics_.queriesHere;
        return r;
      }
      r.body.clear();
    }
  }

  // The query runs on a pool thread and hands chunks over a bounded channel. The reply
  // waits for the first chunk: a query that fails before producing one (deadline, error)
  // still gets its status, a small answer goes out whole, a large one streams.
  auto job = std::make_shared<QueryJob>();
  auto handle = std::make_shared<JobHandle>(job);
  limits.cancel = &job->channel.cancelled();
  job->slot = std::make_unique<QuerySlot>(metrics_.queriesRunning);
  // The pool's threads run at SCHED_IDLE: a heavy query mix must not starve the writer.
  pool_->post([this, job, prepared, limits, format, syntax, key, kind]() mutable {
    detail::ChunkChannel* channel = &job->channel;
    std::exception_ptr error;
    std::size_t bytes = 0;
    auto cpu = threadCpuTime();
    try {
      if (job->channel.cancelled()) throw detail::ChannelClosed{};
      runQuery(writer_, *prepared, limits, format, syntax, [channel, &bytes](std::string_view c) {
        bytes += c.size();
        channel->push(c);
      });
      if (config_.cheapQueryMicros > 0 &&
          threadCpuTime() - cpu <= std::chrono::microseconds(config_.cheapQueryMicros) &&
          bytes <= kWholeReplyBytes)
        cheap_->add(key, static_cast<unsigned>(kind));
    } catch (const detail::ChannelClosed&) {
    } catch (...) {
      error = std::current_exception();
    }
    // The read transaction (ended in runQuery) and the concurrency slot end before the reply
    // can go out: a client that got its answer may run its next query at once.
    prepared.reset();
    job->slot.reset();
    channel->finish(error);
    job.reset();
  });
  handle->job->channel.waitForOutput(kWholeReplyBytes);
  if (handle->job->channel.done()) {
    if (auto error = handle->job->channel.error()) return errorReply(error);
    r.body = handle->job->channel.drain();
    return r;
  }
  r.stream = [handle](const Reply::Write& write) {
    detail::ChunkChannel& channel = handle->job->channel;
    std::string chunk;
    while (channel.pop(chunk))
      if (!write(chunk)) {
        channel.close();
        return;
      }
    if (auto error = channel.error()) std::rethrow_exception(error);
  };
  return r;
}

Reply Endpoint::update(const HttpRequest& http, const UpdateRequest& request) {
  authorizeWrite(http);
  query::parse::Options po;
  po.baseIri = request.baseIri;
  auto parsed = query::parse::parseUpdate(request.text, po);
  query::update::UpdateOptions options;
  options.loadDir = config_.loadDir;
  options.usingGraphs = request.usingGraphs;
  options.usingNamedGraphs = request.usingNamedGraphs;
  options.blankPrefix = freshBlankPrefix();
  options.evaluator = evaluator_;
  query::update::UpdateResult result;
  writer_.run(
      [&](storage::WriteTxn& txn) { result = query::update::execute(txn, parsed, options); });
  Reply r;
  r.contentType = "application/json";
  r.body = nlohmann::json{{"operations", result.operations},
                          {"inserted", result.inserted},
                          {"deleted", result.deleted}}
               .dump();
  return r;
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
  metrics_.record(kind, reply.status,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return reply;
}

Reply Endpoint::graphRead(const GraphStoreRequest& req) {
  auto syntax = negotiateRdf(req.accept, "");
  if (!syntax)
    throw ProtocolError(406, "no acceptable RDF syntax (offer: Turtle, N-Triples, N-Quads, TriG)");
  auto snapshot = std::make_shared<storage::WriterQueue::Read>(writer_.read());
  storage::TermId g = storage::kDefaultGraph;
  if (req.graph) {
    auto id = (*snapshot)->lookup(Term::iri(*req.graph));
    if (!id || !(*snapshot)->graphExists(*id))
      throw ProtocolError(404, "no graph <" + *req.graph + ">");
    g = *id;
  }
  Reply r;
  r.contentType = std::string(storage::mediaType(*syntax));
  if (req.method == GraphStoreRequest::Method::Head) return r;
  std::optional<Term> graphTerm;
  if (req.graph) graphTerm = Term::iri(*req.graph);
  r.stream = [snapshot, g, syntax, graphTerm](const Reply::Write& write) {
    try {
      storage::RdfWriter out(*syntax, [&](std::string_view c) {
        if (!write(c)) throw ClientGone{};
      });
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
      for (storage::Quad q; cursor.next(q);) {
        Term s = term(q.s), p = term(q.p), o = term(q.o);
        out.write(s.view(), p.view(), o.view(),
                  graphTerm ? graphTerm->view() : storage::TermView{});
      }
      out.finish();
    } catch (const ClientGone&) {
    }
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
  if (req.method != M::Delete) {
    if (req.contentType.empty()) throw ProtocolError(415, "the body needs a Content-Type");
    auto syntax = storage::syntaxFromMediaType(req.contentType);
    if (!syntax && req.contentType == "text/plain") syntax = storage::RdfSyntax::NTriples;
    if (!syntax)
      throw ProtocolError(415, "unsupported Content-Type '" + req.contentType +
                                   "' (use text/turtle, application/n-triples, "
                                   "application/n-quads or application/trig)");
    storage::ParseOptions po;
    po.syntax = *syntax;
    po.baseIri = req.graph.value_or("http://localhost/data");
    po.blankPrefix = freshBlankPrefix();
    storage::parseString(
        req.body, po,
        [&](const storage::TermView& s, const storage::TermView& p, const storage::TermView& o,
            const storage::TermView&) {
          quads.push_back({Term::fromView(s), Term::fromView(p), Term::fromView(o), std::nullopt});
        });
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
    Reply r;
    r.contentType = "application/json";
    r.body = R"({"status":"ok"})";
    return r;
  } catch (...) {
    return errorReply(503, "the store does not answer");
  }
}

Reply Endpoint::stats() {
  storage::StoreStats s = store_.read().stats();
  Reply r;
  r.contentType = "application/json";
  r.body = nlohmann::json{{"quads", s.quads},
                          {"terms", s.terms},
                          {"namedGraphs", s.namedGraphs},
                          {"fileBytes", s.fileBytes},
                          {"pageSize", s.pageSize}}
               .dump();
  return r;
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
