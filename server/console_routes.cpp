// SPDX-License-Identifier: MIT
// Console routes: a request path to one of the embedded assets, with the console's headers.
#include "server/console_routes.h"

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "server/console/assets.h"
#include "server/reply.h"
#include "storage/term.h"
#include "storage/term_id.h"

namespace rkg::server {

namespace {

/// The asset a path names: the pages by their routes, the rest under /ui/ as built.
std::string assetPath(std::string_view path) {
  if (path == "/" || path == "/ui" || path == "/ui/") return "/ui/index.html";
  if (path == "/ui/tasks" || path == "/ui/tasks/") return "/ui/tasks.html";
  if (path.starts_with("/ui/tasks/") && path.find('/', 10) == std::string_view::npos)
    return "/ui/task.html";
  if (path == "/ui/kb" || path == "/ui/kb/") return "/ui/kb.html";
  if (path.starts_with("/ui/assets/")) return std::string(path);
  return {};
}

const console::Asset* findAsset(std::string_view path) {
  auto all = console::assets();
  auto it =
      std::lower_bound(all.begin(), all.end(), path,
                       [](const console::Asset& a, std::string_view p) { return a.path < p; });
  return it != all.end() && it->path == path ? &*it : nullptr;
}

/// True when an Accept-Encoding value allows gzip: it names gzip (not with q=0) or "*".
bool acceptsGzip(std::string_view acceptEncoding) {
  const std::size_t at = acceptEncoding.find("gzip");
  if (at == std::string_view::npos) return acceptEncoding.find('*') != std::string_view::npos;
  std::string params;  // what follows "gzip" up to the next coding, without spaces
  for (char c : acceptEncoding.substr(at + 4)) {
    if (c == ',') break;
    if (c != ' ') params += c;
  }
  const bool refused =
      params.starts_with(";q=0") && params.find_first_of("123456789", 4) == std::string::npos;
  return !refused;
}

/// The asset as it was before gzip, for a client that does not accept gzip.
std::string gunzip(const console::Asset& asset) {
  std::string out(asset.size, '\0');
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) throw std::runtime_error("console: inflateInit2");
  z.next_in = const_cast<Bytef*>(asset.gzip.data());
  z.avail_in = static_cast<uInt>(asset.gzip.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  int rc = inflate(&z, Z_FINISH);
  inflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("console: a built-in asset does not inflate");
  return out;
}

constexpr std::string_view kKgs = "https://w3id.org/rkg/kgs#";
constexpr std::string_view kSem = "http://semanticweb.cs.vu.nl/2009/11/sem/";
constexpr std::int64_t kDefaultEventLimit = 5000;
constexpr std::int64_t kMaxEventLimit = 200000;
constexpr std::int64_t kDefaultGraphLimit = 20000;
constexpr std::int64_t kMaxGraphLimit = 200000;

/// A decimal integer parameter in [lo, hi]; ProtocolError 400 naming it otherwise.
std::int64_t integerParam(const Params& params, std::string_view name, std::int64_t fallback,
                          std::int64_t lo, std::int64_t hi) {
  for (const auto& [k, v] : params) {
    if (k != name) continue;
    std::int64_t out = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
    if (ec != std::errc() || end != v.data() + v.size() || out < lo || out > hi)
      throw ProtocolError(400, "statuses: " + std::string(name) + " must be an integer in [" +
                                   std::to_string(lo) + ", " + std::to_string(hi) + "], not '" + v +
                                   "'");
    return out;
  }
  return fallback;
}

std::string_view localName(std::string_view iri) {
  const std::size_t at = iri.find_last_of("#/");
  return at == std::string_view::npos ? iri : iri.substr(at + 1);
}

Reply statusesReply(const storage::QuadStore& store, const HttpRequest& request) {
  using storage::QuadPattern;
  using storage::Term;
  using storage::TermId;
  const Params params = parseForm(request.query);
  std::string graph;
  for (const auto& [k, v] : params)
    if (k == "graph") graph = v;
  if (graph.empty()) throw ProtocolError(400, "statuses: the graph parameter is missing");
  const std::int64_t after = integerParam(params, "after", -1, -1, (std::int64_t{1} << 58));
  const std::int64_t to = integerParam(params, "to", std::numeric_limits<std::int64_t>::max(), -1,
                                       std::numeric_limits<std::int64_t>::max());
  const std::int64_t limit = integerParam(params, "limit", kDefaultEventLimit, 1, kMaxEventLimit);

  nlohmann::json statuses = nlohmann::json::array();
  std::int64_t upTo = after;
  std::int64_t events = 0;
  bool more = false;
  storage::ReadTxn txn = store.read();
  const auto g = txn.lookup(Term::iri(graph));
  const auto tickIndex = txn.lookup(Term::iri(std::string(kKgs) + "tickIndex"));
  const auto hasStatus = txn.lookup(Term::iri(std::string(kKgs) + "hasStatus"));
  const auto halted = txn.lookup(Term::iri(std::string(kKgs) + "Halted"));
  const auto subEvent = txn.lookup(Term::iri(std::string(kSem) + "hasSubEvent"));
  if (g && tickIndex && hasStatus && subEvent && to > after) {
    struct Latest {
      TermId status;
      std::int64_t tick;
    };
    std::unordered_map<TermId, Latest> latest;  // node -> its latest event
    QuadPattern range;
    range.p = *tickIndex;
    range.g = *g;
    range.objectRange = storage::integerIdRange(after + 1, to);
    // POSG: the events in tick order.
    storage::QuadCursor ticks = txn.scan(range);
    storage::QuadCursor statusOf, parentOf;  // reused: probes of one shape each
    storage::Quad q, r;
    while (ticks.next(q)) {
      if (storage::idTag(q.o) != storage::IdTag::Integer) continue;
      const std::int64_t tick = storage::inlineInteger(q.o);
      if (events >= limit && tick != upTo) {
        more = true;  // stop at a tick boundary: every event of ticks <= upTo is read
        break;
      }
      ++events;
      upTo = tick;
      QuadPattern status;
      status.s = q.s;
      status.p = *hasStatus;
      status.g = *g;
      txn.rescan(statusOf, status);
      if (!statusOf.next(r)) continue;
      const TermId s = r.o;
      QuadPattern parent;
      parent.p = *subEvent;
      parent.o = q.s;
      parent.g = *g;
      txn.rescan(parentOf, parent);
      if (!parentOf.next(r)) continue;
      auto [it, fresh] = latest.try_emplace(r.s, Latest{s, tick});
      // A halt comes after the tick of the same index.
      if (!fresh && (tick > it->second.tick || (tick == it->second.tick && halted && s == *halted)))
        it->second = {s, tick};
    }
    std::unordered_map<TermId, std::string> names;  // status id -> its local name
    for (const auto& [node, l] : latest) {
      auto [name, fresh] = names.try_emplace(l.status);
      if (fresh) name->second = std::string(localName(txn.decode(l.status).value));
      statuses.push_back(
          {{"node", txn.decode(node).value}, {"status", name->second}, {"tick", l.tick}});
    }
  }
  Reply reply;
  reply.contentType = "application/json";
  reply.headers.emplace_back("Cache-Control", "no-store");
  reply.body = nlohmann::json{{"after", after},
                              {"upTo", upTo},
                              {"more", more},
                              {"events", events},
                              {"statuses", std::move(statuses)}}
                   .dump();
  return reply;
}

/// A term as the console's scripts read SPARQL JSON bindings: its value (IRI, label, lexical
/// form).
const std::string& termValue(const storage::Snapshot& txn, storage::TermId id,
                             std::unordered_map<storage::TermId, std::string>& cache) {
  auto [it, fresh] = cache.try_emplace(id);
  if (fresh) it->second = txn.decode(id).value;
  return it->second;
}

Reply graphReply(const storage::QuadStore& store, const HttpRequest& request) {
  const Params params = parseForm(request.query);
  std::string graph;
  for (const auto& [k, v] : params)
    if (k == "graph") graph = v;
  if (graph.empty()) throw ProtocolError(400, "graph: the graph parameter is missing");
  const std::int64_t limit = integerParam(params, "limit", kDefaultGraphLimit, 1, kMaxGraphLimit);
  storage::ReadTxn txn = store.read();
  nlohmann::json triples = nlohmann::json::array();
  if (const auto g = txn.lookup(storage::Term::iri(graph))) {
    if (txn.count({.g = *g}, static_cast<std::uint64_t>(limit) + 1) >
        static_cast<std::uint64_t>(limit))
      throw ProtocolError(413, "graph: <" + graph +
                                   "> holds more than limit = " + std::to_string(limit) + " quads");
    std::unordered_map<storage::TermId, std::string> values;
    storage::QuadPattern all;
    all.g = *g;
    storage::QuadCursor c = txn.scan(all);
    storage::Quad q;
    while (c.next(q))
      triples.push_back(
          {termValue(txn, q.s, values), termValue(txn, q.p, values), termValue(txn, q.o, values)});
  }
  Reply reply;
  reply.contentType = "application/json";
  reply.headers.emplace_back("Cache-Control", "no-store");
  reply.body = nlohmann::json{{"graph", graph}, {"triples", std::move(triples)}}.dump();
  return reply;
}

}  // namespace

Reply consoleGraph(const storage::QuadStore& store, const HttpRequest& request) {
  try {
    return graphReply(store, request);
  } catch (...) {
    return errorReply(std::current_exception());
  }
}

Reply consoleStatuses(const storage::QuadStore& store, const HttpRequest& request) {
  try {
    return statusesReply(store, request);
  } catch (...) {
    return errorReply(std::current_exception());
  }
}

Reply consoleReply(const HttpRequest& request) {
  const std::string path = assetPath(request.path);
  const console::Asset* asset = path.empty() ? nullptr : findAsset(path);
  if (asset == nullptr) {
    Reply r = errorReply(404, console::assets().empty()
                                  ? "this rkgd was built without the console (RKG_WITH_CONSOLE)"
                                  : "no console page " + request.path);
    r.headers.emplace_back("Content-Security-Policy", std::string(kConsoleCsp));
    return r;
  }
  Reply r;
  r.headers.emplace_back("Content-Security-Policy", std::string(kConsoleCsp));
  r.headers.emplace_back("X-Content-Type-Options", "nosniff");
  r.headers.emplace_back("Referrer-Policy", "no-referrer");
  r.headers.emplace_back("Cache-Control", "no-cache");  // revalidated through the ETag
  r.headers.emplace_back("ETag", std::string(asset->etag));
  r.headers.emplace_back("Vary", "Accept-Encoding");
  if (request.header("if-none-match") == asset->etag) {
    r.status = 304;
    return r;
  }
  // Debian's cpp-httplib (built with zlib and brotli) compresses every body whose type starts
  // with "text/" again, after our Content-Encoding. Its test is case-sensitive and media types
  // are not (RFC 9110 §8.3.1): "Text/css" passes it by and means the same to a browser.
  r.contentType = std::string(asset->contentType);
  if (r.contentType.starts_with("text/")) r.contentType[0] = 'T';
  if (acceptsGzip(request.header("accept-encoding"))) {
    r.headers.emplace_back("Content-Encoding", "gzip");
    r.body.assign(reinterpret_cast<const char*>(asset->gzip.data()), asset->gzip.size());
  } else {
    r.body = gunzip(*asset);
  }
  return r;
}

}  // namespace rkg::server
