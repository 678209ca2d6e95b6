// SPDX-License-Identifier: MIT
// An HTTP load client for SPARQL endpoints: writer clients post 12-triple INSERT DATA
// transactions, reader clients run a query mix, each on its own keep-alive connection.
//
//   rkg_http_load --url http://127.0.0.1:7878/sparql [--update-url URL] [--writers 1]
//                 [--readers 0] [--queries DIR] [--seconds 10] [--tag T] [--update-mode form]
//                 [--only q01,q10] [--token T] [--check]
//
// Prints one JSON object: per side the operations, rate, p50/p99 latency (ms) and errors.
// --check counts the live graph afterwards and compares with the acknowledged writes.
#include <httplib.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Options {
  std::string host = "127.0.0.1";
  int port = 7878;
  std::string path = "/sparql";
  std::string updatePath;
  int writers = 1;
  int readers = 0;
  std::string queries;
  std::vector<std::string> only;
  double seconds = 10;
  std::string tag;
  bool formUpdates = true;
  bool get = true;
  std::string token;
  bool check = false;
};

/// host, port and path of an http:// URL.
void splitUrl(const std::string& url, std::string& host, int& port, std::string& path) {
  std::string rest = url.rfind("http://", 0) == 0 ? url.substr(7) : url;
  auto slash = rest.find('/');
  std::string hp = rest.substr(0, slash);
  path = slash == std::string::npos ? "/" : rest.substr(slash);
  auto colon = hp.rfind(':');
  host = hp.substr(0, colon);
  port = colon == std::string::npos ? 80 : std::stoi(hp.substr(colon + 1));
}

std::string formEncode(std::string_view s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  out.reserve(s.size() * 3 / 2);
  for (unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

/// The i-th tick event of a live task: the 12 triples of the shared kit's
/// bench_common.tx_triples (same terms, same shapes).
std::string txUpdate(const std::string& tag, long i) {
  char ev[128], prev[128], node[128], task[128], ts[320], buf[256];
  std::snprintf(ev, sizeof ev, "<http://example.org/revt#live_%s_e%06ld>", tag.c_str(), i);
  std::snprintf(prev, sizeof prev, "<http://example.org/revt#live_%s_e%06ld>", tag.c_str(), i - 1);
  std::snprintf(node, sizeof node, "<http://example.org/kgr#bt_live_%s_n%02ld>", tag.c_str(),
                i % 12);
  std::snprintf(task, sizeof task, "<http://example.org/kgr#task_live_%s>", tag.c_str());
  // 2025-01-01T00:00:00Z + 50 ms * i (the kit's _TX_BASE)
  long ms = 50 * i;
  std::time_t secs = 1735689600 + ms / 1000;
  std::tm tm{};
  gmtime_r(&secs, &tm);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  std::snprintf(ts, sizeof ts, "%s.%03ldZ", buf, ms % 1000);
  const char* status = i % 97 == 96 ? "Failure" : (i % 10 == 9 ? "Success" : "Running");
  const std::string k = "http://example.org/kgs#", s = "http://semanticweb.cs.vu.nl/2009/11/sem/",
                    r = "http://example.org/kgr#";
  std::string E = ev;
  std::ostringstream b;
  b << "INSERT DATA { GRAPH <http://example.org/kgr#graph_task_live_" << tag << "> { ";
  b << E << " <http://www.w3.org/1999/02/22-rdf-syntax-ns#type> <" << k << "ActionNodeEvent> . ";
  b << E << " <" << s << "hasTimeStamp> \"" << ts
    << "\"^^<http://www.w3.org/2001/XMLSchema#dateTime> . ";
  b << E << " <" << k << "hasStatus> <http://example.org/revt#" << status << "> . ";
  b << E << " <" << s << "hasActor> <" << r << "robot_1> . ";
  b << E << " <" << s << "hasPlace> <" << r << "kitchen_table> . ";
  b << E << " <" << k << "tickIndex> \"" << i
    << "\"^^<http://www.w3.org/2001/XMLSchema#integer> . ";
  b << node << " <" << s << "hasSubEvent> " << E << " . ";
  if (i)
    b << prev << " <" << k << "nextEvent> " << E << " . ";
  else
    b << task << " <" << k << "hasFirstEvent> " << E << " . ";
  b << E << " <http://www.w3.org/2000/01/rdf-schema#label> \"tick " << i << "\" . ";
  std::snprintf(buf, sizeof buf, "\"%.3f %.3f %.3f 0 0 0 1\"", 0.4 + (i % 7) * 0.01, 0.1, 0.3);
  b << E << " <" << k << "eefPose> " << buf << " . ";
  std::snprintf(buf, sizeof buf, "\"%.3f\"^^<http://www.w3.org/2001/XMLSchema#double>",
                0.08 - (i % 9) * 0.005);
  b << E << " <" << k << "gripperWidth> " << buf << " . ";
  b << E << " <" << k << "inTask> " << task << " . ";
  b << "} }";
  return b.str();
}

struct Side {
  std::vector<double> latMs;
  long errors = 0;
  std::string firstError;
};

double percentile(std::vector<double>& v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  std::size_t i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

nlohmann::json summary(std::vector<Side>& sides, double seconds) {
  std::vector<double> all;
  long errors = 0;
  std::string first;
  for (auto& s : sides) {
    all.insert(all.end(), s.latMs.begin(), s.latMs.end());
    errors += s.errors;
    if (first.empty()) first = s.firstError;
  }
  nlohmann::json j;
  j["ops"] = all.size();
  j["per_s"] = std::round(static_cast<double>(all.size()) / seconds * 10) / 10;
  j["p50_ms"] = std::round(percentile(all, 0.5) * 1000) / 1000;
  j["p99_ms"] = std::round(percentile(all, 0.99) * 1000) / 1000;
  j["errors"] = errors;
  if (!first.empty()) j["first_error"] = first;
  return j;
}

std::unique_ptr<httplib::Client> connect(const Options& o) {
  auto c = std::make_unique<httplib::Client>(o.host, o.port);
  c->set_keep_alive(true);
  c->set_tcp_nodelay(true);
  c->set_read_timeout(std::chrono::seconds(600));
  c->set_connection_timeout(std::chrono::seconds(10));
  if (!o.token.empty()) c->set_bearer_token_auth(o.token);
  return c;
}

bool postUpdate(httplib::Client& c, const Options& o, const std::string& text, std::string& err) {
  httplib::Result r = o.formUpdates ? c.Post(o.updatePath, "update=" + formEncode(text),
                                             "application/x-www-form-urlencoded")
                                    : c.Post(o.updatePath, text, "application/sparql-update");
  if (!r) {
    err = "connection: " + httplib::to_string(r.error());
    return false;
  }
  if (r->status != 200 && r->status != 204) {
    err = "HTTP " + std::to_string(r->status) + ": " + r->body.substr(0, 200);
    return false;
  }
  return true;
}

bool runQuery(httplib::Client& c, const Options& o, const std::string& text, bool graph,
              std::string& err, std::string* body = nullptr) {
  httplib::Headers h{{"Accept", graph ? "application/n-triples, text/plain;q=0.9"
                                      : "application/sparql-results+json"}};
  httplib::Result r =
      o.get ? c.Get(o.path + "?query=" + formEncode(text), h)
            : c.Post(o.path, h, "query=" + formEncode(text), "application/x-www-form-urlencoded");
  if (!r) {
    err = "connection: " + httplib::to_string(r.error());
    return false;
  }
  if (r->status != 200) {
    err = "HTTP " + std::to_string(r->status) + ": " + r->body.substr(0, 200);
    return false;
  }
  if (body) *body = std::move(r->body);
  return true;
}

struct Query {
  std::string name, text;
  bool graph = false;
};

/// True for CONSTRUCT and DESCRIBE: the first keyword after the prologue (comments, PREFIX
/// and BASE declarations) names the form.
bool isGraphQuery(const std::string& text) {
  std::istringstream in(text);
  std::string line, word;
  std::string body;
  while (std::getline(in, line)) body += line.substr(0, line.find('#')) + "\n";
  std::istringstream words(body);
  while (words >> word) {
    for (auto& ch : word) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    if (word == "PREFIX") {
      words >> word >> word;  // the prefix name and its IRI
      continue;
    }
    if (word == "BASE") {
      words >> word;
      continue;
    }
    return word == "CONSTRUCT" || word == "DESCRIBE";
  }
  return false;
}

std::vector<Query> loadQueries(const Options& o) {
  std::vector<Query> out;
  if (o.queries.empty()) return out;
  std::vector<std::filesystem::path> files;
  for (auto& e : std::filesystem::directory_iterator(o.queries))
    if (e.path().extension() == ".rq") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (auto& f : files) {
    std::string name = f.stem().string();
    if (!o.only.empty() && std::none_of(o.only.begin(), o.only.end(), [&](const std::string& p) {
          return name.rfind(p, 0) == 0;
        }))
      continue;
    std::ifstream in(f);
    std::stringstream ss;
    ss << in.rdbuf();
    Query q{name, ss.str()};
    q.graph = isGraphQuery(q.text);
    out.push_back(std::move(q));
  }
  return out;
}

std::vector<std::string> splitComma(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, ',');)
    if (!part.empty()) out.push_back(part);
  return out;
}

int usage() {
  std::fputs(
      "usage: rkg_http_load --url http://HOST:PORT/sparql [--update-url URL] [--writers N]\n"
      "  [--readers N] [--queries DIR] [--only q01,q10] [--seconds S] [--tag T]\n"
      "  [--update-mode form|direct] [--post] [--token T] [--check]\n",
      stderr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::string url, updateUrl;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--url")
      url = value();
    else if (a == "--update-url")
      updateUrl = value();
    else if (a == "--writers")
      o.writers = std::stoi(value());
    else if (a == "--readers")
      o.readers = std::stoi(value());
    else if (a == "--queries")
      o.queries = value();
    else if (a == "--only")
      o.only = splitComma(value());
    else if (a == "--seconds")
      o.seconds = std::stod(value());
    else if (a == "--tag")
      o.tag = value();
    else if (a == "--update-mode")
      o.formUpdates = value() != "direct";
    else if (a == "--post")
      o.get = false;
    else if (a == "--token")
      o.token = value();
    else if (a == "--check")
      o.check = true;
    else
      return usage();
  }
  if (url.empty()) return usage();
  splitUrl(url, o.host, o.port, o.path);
  if (updateUrl.empty()) {
    o.updatePath = o.path;
  } else {
    std::string h;
    int p;
    splitUrl(updateUrl, h, p, o.updatePath);
  }
  if (o.tag.empty()) o.tag = "ld" + std::to_string(std::time(nullptr));
  std::vector<Query> queries;
  try {
    queries = loadQueries(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cannot read queries: %s\n", e.what());
    return 2;
  }
  if (o.readers > 0 && queries.empty()) {
    std::fputs("--readers needs --queries with .rq files\n", stderr);
    return 2;
  }

  std::vector<Side> writers(static_cast<std::size_t>(o.writers));
  std::vector<Side> readers(static_cast<std::size_t>(o.readers));
  std::vector<long> written(static_cast<std::size_t>(o.writers), 0);
  std::atomic<bool> stop{false};
  auto start = Clock::now();
  auto end =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
  std::vector<std::thread> threads;
  for (int w = 0; w < o.writers; ++w) {
    threads.emplace_back([&, w] {
      auto c = connect(o);
      Side& side = writers[static_cast<std::size_t>(w)];
      std::string tag = o.tag + "_w" + std::to_string(w);
      long i = 0;
      while (!stop.load(std::memory_order_relaxed) && Clock::now() < end) {
        std::string text = txUpdate(tag, i);
        std::string err;
        auto t0 = Clock::now();
        if (postUpdate(*c, o, text, err)) {
          side.latMs.push_back(
              std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
          ++i;
        } else {
          if (side.firstError.empty()) side.firstError = err;
          if (++side.errors > 50) break;
        }
      }
      written[static_cast<std::size_t>(w)] = i;
    });
  }
  std::vector<std::vector<std::pair<std::size_t, double>>> perQuery(
      static_cast<std::size_t>(o.readers));
  for (int r = 0; r < o.readers; ++r) {
    threads.emplace_back([&, r] {
      auto c = connect(o);
      Side& side = readers[static_cast<std::size_t>(r)];
      std::size_t k = static_cast<std::size_t>(r) % queries.size();
      while (!stop.load(std::memory_order_relaxed) && Clock::now() < end) {
        const Query& q = queries[k];
        std::string err;
        auto t0 = Clock::now();
        if (runQuery(*c, o, q.text, q.graph, err)) {
          double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
          side.latMs.push_back(ms);
          perQuery[static_cast<std::size_t>(r)].emplace_back(k, ms);
        } else {
          if (side.firstError.empty()) side.firstError = q.name + ": " + err;
          if (++side.errors > 50) break;
        }
        k = (k + 1) % queries.size();
      }
    });
  }
  for (auto& t : threads) t.join();
  double seconds = std::chrono::duration<double>(Clock::now() - start).count();

  nlohmann::json out;
  out["seconds"] = std::round(seconds * 100) / 100;
  out["writers"] = o.writers;
  out["readers"] = o.readers;
  if (o.writers > 0) {
    out["write"] = summary(writers, seconds);
    out["write"]["triples_per_s"] = std::round(out["write"]["per_s"].get<double>() * 12 * 10) / 10;
  }
  if (o.readers > 0) {
    out["query"] = summary(readers, seconds);
    nlohmann::json per = nlohmann::json::object();
    for (std::size_t k = 0; k < queries.size(); ++k) {
      std::vector<double> lat;
      for (auto& v : perQuery)
        for (auto& [qk, ms] : v)
          if (qk == k) lat.push_back(ms);
      per[queries[k].name] = {{"n", lat.size()},
                              {"p50_ms", std::round(percentile(lat, 0.5) * 1000) / 1000},
                              {"p99_ms", std::round(percentile(lat, 0.99) * 1000) / 1000}};
    }
    out["per_query"] = per;
  }
  if (o.check && o.writers > 0) {
    auto c = connect(o);
    long missing = 0;
    for (int w = 0; w < o.writers; ++w) {
      std::string q =
          "SELECT (COUNT(*) AS ?n) WHERE { GRAPH <http://example.org/kgr#graph_task_live_" + o.tag +
          "_w" + std::to_string(w) + "> { ?s ?p ?o } }";
      std::string err, body;
      if (!runQuery(*c, o, q, false, err, &body)) {
        out["check_error"] = err;
        break;
      }
      try {
        auto j = nlohmann::json::parse(body);
        long n = std::stol(j["results"]["bindings"][0]["n"]["value"].get<std::string>());
        // Every acknowledged write is there; a write in flight at the end may have landed too.
        long expected = written[static_cast<std::size_t>(w)] * 12;
        if (n < expected) missing += expected - n;
      } catch (const std::exception& e) {
        out["check_error"] = std::string("bad count answer: ") + e.what();
      }
    }
    out["missing_triples"] = missing;
  }
  std::cout << out.dump() << std::endl;
  return 0;
}
