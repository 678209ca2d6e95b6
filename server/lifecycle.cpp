// SPDX-License-Identifier: MIT
// Retention, pruning and backups of a store (see lifecycle.h).
#include "server/lifecycle.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <ctime>
#include <map>
#include <optional>
#include <stdexcept>

#include "storage/backup.h"
#include "storage/commit_observer.h"
#include "storage/error.h"

namespace rkg::server {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::string_view kSem = "http://semanticweb.cs.vu.nl/2009/11/sem/";
constexpr std::string_view kStateNames[] = {"Succeeded", "Failed", "Cancelled"};

double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

/// Seconds since the epoch of an xsd:dateTime lexical form (fraction ignored; "Z", an offset
/// or none, read as UTC), or nullopt.
std::optional<std::int64_t> epochSeconds(std::string_view v) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0, s = 0;
  if (std::sscanf(std::string(v.substr(0, 19)).c_str(), "%4d-%2d-%2dT%2d:%2d:%2d", &y, &mo, &d, &h,
                  &mi, &s) != 6)
    return std::nullopt;
  std::tm tm{};
  tm.tm_year = y - 1900;
  tm.tm_mon = mo - 1;
  tm.tm_mday = d;
  tm.tm_hour = h;
  tm.tm_min = mi;
  tm.tm_sec = s;
  std::int64_t t = timegm(&tm);
  if (auto sign = v.find_first_of("+-", 19);
      sign != std::string_view::npos && sign + 6 <= v.size()) {
    int oh = 0, om = 0;
    if (std::sscanf(std::string(v.substr(sign + 1, 5)).c_str(), "%2d:%2d", &oh, &om) == 2)
      t -= (v[sign] == '-' ? -1 : 1) * (oh * 3600 + om * 60);
  }
  return t;
}

/// A history graph and what its task graph says about the task.
struct Candidate {
  std::string id, graph;
  storage::TermId graphId = 0;
  bool ended = false;
  std::optional<std::int64_t> submitted, end;
};

/// The first object of `predicate` in graph `g`, if any.
std::optional<storage::Term> firstObject(const storage::Snapshot& snap, storage::TermId g,
                                         const std::string& predicate) {
  auto p = snap.lookup(storage::Term::iri(predicate));
  if (!p) return std::nullopt;
  storage::QuadPattern pat;
  pat.p = *p;
  pat.g = g;
  auto cursor = snap.scan(pat);
  storage::Quad q;
  if (!cursor.next(q)) return std::nullopt;
  return snap.decode(q.o);
}

std::vector<Candidate> historyGraphs(const storage::Snapshot& snap, const PruneOptions& o) {
  const std::string history = o.graphPrefix + "history/", task = o.graphPrefix + "task/";
  const std::string kgsState = "https://w3id.org/rkg/kgs#";
  std::vector<Candidate> out;
  for (storage::TermId g : snap.namedGraphs()) {
    storage::Term name = snap.decode(g);
    if (!name.isIri() || name.value.rfind(history, 0) != 0) continue;
    Candidate c;
    c.id = name.value.substr(history.size());
    c.graph = name.value;
    c.graphId = g;
    if (auto tg = snap.lookup(storage::Term::iri(task + c.id)); tg && snap.graphExists(*tg)) {
      // kgs:hasTaskState names the state; any namespace ending in #<State> counts.
      storage::QuadPattern pat;
      pat.g = *tg;
      auto cursor = snap.scan(pat);
      for (storage::Quad q; cursor.next(q);) {
        storage::Term p = snap.decode(q.p);
        if (p.value.size() > 12 && p.value.ends_with("#hasTaskState")) {
          storage::Term s = snap.decode(q.o);
          for (std::string_view ended : kStateNames)
            c.ended = c.ended || s.value.ends_with("#" + std::string(ended));
        }
      }
      (void)kgsState;
      if (auto t = firstObject(snap, *tg, std::string(kSem) + "hasTimeStamp"))
        c.submitted = epochSeconds(t->value);
      if (auto t = firstObject(snap, *tg, std::string(kSem) + "hasEndTimeStamp"))
        c.end = epochSeconds(t->value);
    }
    out.push_back(std::move(c));
  }
  return out;
}

/// The candidates `policy` drops.
std::vector<Candidate> selectDropped(std::vector<Candidate> all, const RetentionPolicy& policy,
                                     const PruneOptions& o) {
  std::vector<Candidate> drop;
  if (policy.kind == RetentionPolicy::Kind::Forever) return drop;
  if (policy.kind == RetentionPolicy::Kind::Days) {
    const std::int64_t now =
        std::chrono::duration_cast<std::chrono::seconds>(o.now.time_since_epoch()).count();
    const std::int64_t cutoff = now - static_cast<std::int64_t>(policy.n) * 86400;
    for (auto& c : all) {
      const auto when = c.end ? c.end : c.submitted;
      if (c.ended && when && *when <= cutoff) drop.push_back(std::move(c));
    }
    return drop;
  }
  // tasks:N: the N most recently submitted tasks keep theirs (unknown times count as oldest).
  std::stable_sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) {
    return a.submitted.value_or(INT64_MIN) > b.submitted.value_or(INT64_MIN);
  });
  for (std::size_t i = static_cast<std::size_t>(policy.n); i < all.size(); ++i)
    if (all[i].ended) drop.push_back(std::move(all[i]));
  return drop;
}

std::int64_t pragma(const storage::Snapshot& txn, std::string_view name) {
  auto& st = txn.statement("PRAGMA " + std::string(name));
  std::int64_t v = st.step() ? st.int64(0) : 0;
  st.reset();
  return v;
}

std::string jsonString(std::string_view s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

}  // namespace

RetentionPolicy RetentionPolicy::parse(std::string_view text) {
  RetentionPolicy p;
  if (text == "forever" || text.empty()) return p;
  auto colon = text.find(':');
  std::string_view kind = text.substr(0, colon);
  std::string_view number = colon == std::string_view::npos ? "" : text.substr(colon + 1);
  std::uint64_t n = 0;
  auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), n);
  const bool numberOk =
      !number.empty() && ec == std::errc() && end == number.data() + number.size();
  if (kind == "days" && numberOk) {
    p.kind = Kind::Days;
  } else if (kind == "tasks" && numberOk) {
    p.kind = Kind::Tasks;
  } else {
    throw std::invalid_argument("retention: expected forever, days:N or tasks:N, got '" +
                                std::string(text) + "'");
  }
  p.n = n;
  return p;
}

std::string RetentionPolicy::toString() const {
  switch (kind) {
    case Kind::Days:
      return "days:" + std::to_string(n);
    case Kind::Tasks:
      return "tasks:" + std::to_string(n);
    case Kind::Forever:
      break;
  }
  return "forever";
}

std::string PruneReport::toJson() const {
  std::string g = "[";
  for (std::size_t i = 0; i < graphs.size(); ++i) g += (i ? "," : "") + jsonString(graphs[i]);
  g += "]";
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "\"quads\":%llu,\"transactions\":%llu,\"longestStepMs\":%.2f,"
      "\"longestRunMs\":%.2f,\"seconds\":%.3f,\"incrementalVacuum\":%s,"
      "\"vacuumedPages\":%llu,\"freePages\":%llu,\"pageSize\":%llu}",
      static_cast<unsigned long long>(quads), static_cast<unsigned long long>(transactions),
      longestStepMs, longestRunMs, seconds, incrementalVacuum ? "true" : "false",
      static_cast<unsigned long long>(vacuumedPages), static_cast<unsigned long long>(freePages),
      static_cast<unsigned long long>(pageSize));
  return "{\"graphs\":" + g + "," + buf;
}

PruneReport prune(const storage::QuadStore& store, const WriteRunner& write,
                  const RetentionPolicy& policy, const PruneOptions& options) {
  const auto start = Clock::now();
  PruneReport r;
  std::vector<Candidate> dropped;
  {
    storage::ReadTxn snap = store.read();
    dropped = selectDropped(historyGraphs(snap, options), policy, options);
  }
  for (const auto& c : dropped) r.graphs.push_back(c.graph);
  // One step: a transaction of its own, its work and its whole run timed.
  auto step = [&](const std::function<void(storage::WriteTxn&)>& body) {
    const auto submitted = Clock::now();
    double work = 0;
    write([&](storage::WriteTxn& txn) {
      const auto t = Clock::now();
      body(txn);
      work = msSince(t);
    });
    ++r.transactions;
    r.longestStepMs = std::max(r.longestStepMs, work);
    r.longestRunMs = std::max(r.longestRunMs, msSince(submitted));
    return work;
  };
  if (!options.dryRun) {
    std::size_t size = std::max<std::size_t>(1, options.batchQuads);
    for (const auto& c : dropped) {
      for (bool more = true; more;) {
        const double took = step([&](storage::WriteTxn& txn) {
          storage::QuadPattern pat;
          pat.g = c.graphId;
          std::vector<storage::Quad> batch;
          {
            auto cursor = txn.scan(pat);
            for (storage::Quad q; batch.size() < size && cursor.next(q);) batch.push_back(q);
          }
          for (const auto& q : batch) r.quads += txn.erase(q) ? 1 : 0;
          more = batch.size() == size;
          if (!more) txn.clearGraph(c.graphId, true);  // empty now: the graph itself goes
        });
        // The next step's size from this one's pace (a loaded machine slows every step).
        const double next = static_cast<double>(size) * options.targetStepMs / std::max(0.1, took);
        size = static_cast<std::size_t>(std::clamp(next, 100.0, 20000.0));
      }
    }
  }
  // Space: with auto_vacuum = INCREMENTAL the free pages go back to the file system a step
  // at a time; otherwise they stay in the file, and later writes reuse them.
  for (bool more = true; more;) {
    more = false;
    step([&](storage::WriteTxn& txn) {
      r.pageSize = static_cast<std::uint64_t>(pragma(txn, "page_size"));
      r.incrementalVacuum = pragma(txn, "auto_vacuum") == 2;
      const std::int64_t before = pragma(txn, "freelist_count");
      if (r.incrementalVacuum && !options.dryRun && before > 0) {
        auto& st =
            txn.statement("PRAGMA incremental_vacuum(" + std::to_string(options.vacuumPages) + ")");
        while (st.step()) {
        }
        st.reset();
      }
      const std::int64_t after = pragma(txn, "freelist_count");
      r.freePages = static_cast<std::uint64_t>(after);
      r.vacuumedPages += static_cast<std::uint64_t>(std::max<std::int64_t>(0, before - after));
      more = r.incrementalVacuum && !options.dryRun && after > 0 && after < before;
    });
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

namespace {

struct CliArgs {
  std::map<std::string, std::string> opts;
  bool help = false;
};

CliArgs parseCli(const std::vector<std::string>& args,
                 std::initializer_list<std::string_view> flags) {
  CliArgs a;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& s = args[i];
    if (s == "--help" || s == "-h") {
      a.help = true;
    } else if (s.rfind("--", 0) == 0 && s.size() > 2) {
      std::string name = s.substr(2);
      if (auto eq = name.find('='); eq != std::string::npos)
        a.opts[name.substr(0, eq)] = name.substr(eq + 1);
      else if (std::find(flags.begin(), flags.end(), name) != flags.end())
        a.opts[name] = "1";
      else if (i + 1 < args.size())
        a.opts[name] = args[++i];
      else
        throw std::invalid_argument("option --" + name + " needs a value");
    } else {
      throw std::invalid_argument("unexpected argument '" + s + "'");
    }
  }
  return a;
}

constexpr const char* kBackupUsage = R"(usage: rkg backup --db PATH --out FILE [--overwrite]

Copies the store at PATH, while rkgd (or anything else) goes on writing to it, into FILE: one
consistent snapshot (the data of one committed version), a store file of its own that rkgd
and rkg open as they are. FILE is written under a temporary name and renamed into place, so
it is whole or absent; an existing FILE is refused unless --overwrite.
Restore: stop rkgd, move the store file and its -wal and -shm files away, copy FILE to the
store's path, start rkgd (or run rkgd --db FILE).
)";

constexpr const char* kPruneUsage =
    R"(usage: rkg prune --db PATH [--retention forever|days:N|tasks:N] [--config FILE]
                 [--graph-prefix IRI] [--batch-quads N] [--dry-run]

Applies a retention policy to the store's raw tick events (the history graphs
<graph-prefix>history/<id>): days:N drops the history of tasks that ended N or more days ago,
tasks:N keeps the history of the N most recently submitted tasks. Task graphs, abstracted
experience (<graph-prefix>kb/<id>), the knowledge base and all other graphs are kept; a task
that has not ended keeps its history. Quads are deleted in steps of about 20 ms of the
writer's time each (the first of BATCH-QUADS quads, default 1000), so that writers wait at
most one step; on a store with auto_vacuum = INCREMENTAL the freed pages
are then given back to the file system, otherwise later writes reuse them. The policy comes
from --retention, else from the `retention` key of --config FILE (rkgd's config file). Prints
a JSON report (graphs, quads, longest step). rkgd applies the same policy itself every
prune-interval-s seconds.
)";

std::string readRetentionKey(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::invalid_argument("cannot read config file " + path);
  std::string found = "forever";
  char line[4096];
  while (std::fgets(line, sizeof line, f)) {
    std::string_view l(line);
    while (!l.empty() && (l.back() == '\n' || l.back() == '\r' || l.back() == ' '))
      l.remove_suffix(1);
    while (!l.empty() && (l.front() == ' ' || l.front() == '\t')) l.remove_prefix(1);
    if (l.rfind("retention", 0) != 0) continue;
    auto eq = l.find('=');
    if (eq == std::string_view::npos ||
        l.substr(0, eq).find_first_not_of("retention \t") != std::string_view::npos)
      continue;
    std::string_view v = l.substr(eq + 1);
    while (!v.empty() && (v.front() == ' ' || v.front() == '\t')) v.remove_prefix(1);
    if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
    found = std::string(v);
  }
  std::fclose(f);
  return found;
}

}  // namespace

int backupMain(const std::vector<std::string>& args) {
  CliArgs a = parseCli(args, {"overwrite"});
  if (a.help) return std::fputs(kBackupUsage, stdout), 0;
  if (!a.opts.count("db") || !a.opts.count("out"))
    throw std::invalid_argument("rkg backup needs --db PATH and --out FILE");
  storage::StoreOptions so;
  so.readOnly = true;
  storage::QuadStore store(a.opts["db"], so);
  storage::BackupOptions bo;
  bo.overwrite = a.opts.count("overwrite") > 0;
  const auto r = storage::backup(store, a.opts["out"], bo);
  std::printf("{\"file\":%s,\"dataVersion\":%llu,\"bytes\":%llu,\"seconds\":%.3f}\n",
              jsonString(a.opts["out"]).c_str(), static_cast<unsigned long long>(r.dataVersion),
              static_cast<unsigned long long>(r.bytes), r.seconds);
  return 0;
}

int pruneMain(const std::vector<std::string>& args) {
  CliArgs a = parseCli(args, {"dry-run"});
  if (a.help) return std::fputs(kPruneUsage, stdout), 0;
  if (!a.opts.count("db")) throw std::invalid_argument("rkg prune needs --db PATH");
  std::string text = a.opts.count("retention") ? a.opts["retention"]
                     : a.opts.count("config")  ? readRetentionKey(a.opts["config"])
                                               : "";
  if (text.empty())
    throw std::invalid_argument("rkg prune needs --retention POLICY or --config FILE");
  const RetentionPolicy policy = RetentionPolicy::parse(text);
  PruneOptions po;
  if (a.opts.count("graph-prefix")) po.graphPrefix = a.opts["graph-prefix"];
  if (a.opts.count("batch-quads"))
    po.batchQuads = std::max<std::size_t>(1, std::stoul(a.opts["batch-quads"]));
  po.dryRun = a.opts.count("dry-run") > 0;
  storage::QuadStore store(a.opts["db"]);
  const auto report = prune(
      store,
      [&store](const std::function<void(storage::WriteTxn&)>& body) {
        storage::WriteTxn txn = store.write();
        body(txn);
        txn.commit();
      },
      policy, po);
  std::printf("%s\n", report.toJson().c_str());
  return 0;
}

}  // namespace rkg::server
