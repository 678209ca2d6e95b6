// SPDX-License-Identifier: MIT
// `rkg`: load, dump and inspect an rkg store from the command line.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#if RKG_WITH_EXECUTOR
#include "drivers/factory.h"
#include "executor/control/scenario.h"
#include "executor/robot/scenario_task.h"
#include "executor/specify/cli.h"
#endif
#include "query/engine.h"
#include "query/results/writer.h"
#include "server/lifecycle.h"
#include "server/upstream/outbox_cli.h"
#include "storage/bulk_loader.h"
#include "storage/quad_store.h"
#include "storage/rdf_writer.h"

using namespace rkg::storage;

namespace {

constexpr const char* kUsage = R"(usage: rkg COMMAND [OPTIONS]

Commands:
  load    load RDF files into a store
  dump    write a store's quads as N-Quads, TriG, N-Triples or Turtle
  stats   print counts of a store
  query   run a SPARQL query against a store
  outbox  show the replication outbox of a store (rkgd --upstream)
  backup  copy a live store into one file, consistently, while writes go on
  prune   drop raw tick history by a retention policy (days:N or tasks:N)
  simulate  run a manipulation scenario in the Kinova Gen3 simulator
  specify   choose constraints for a task context from the knowledge base

Run `rkg COMMAND --help` for a command's options.
)";

constexpr const char* kLoadUsage = R"(usage: rkg load --db PATH [--graph IRI] [--format F] FILE...

Loads each FILE (N-Triples .nt, N-Quads .nq, Turtle .ttl, TriG .trig; `-` reads standard
input) in its own transaction: a file with a syntax error loads nothing and stops the command.
A store that does not exist yet is built under PATH.loading and renamed to PATH when every
file has loaded, so a failed or killed load leaves no store at PATH.
  --db PATH      the store (created if missing)
  --graph IRI    put every statement into this named graph
  --format F     nt, nq, ttl or trig (default: from each file's extension)
  --base IRI     base IRI for relative IRIs (default: the file's file:// IRI)
  --page-size N  page size of a new store, bytes (a power of two, 512-65536; default 1024,
                 as rkgd's page-size; a store that exists keeps its own)
  --quiet        no progress on stderr
)";

constexpr const char* kDumpUsage =
    R"(usage: rkg dump --db PATH [--graph IRI] [--format nq|trig|nt|ttl] [--out FILE]

Writes the store (or one graph: an IRI, or `default`) to standard output or FILE.
Default format: nq (nt/ttl write triples only and are meant for one graph).
)";

constexpr const char* kStatsUsage = R"(usage: rkg stats --db PATH [--check]

Prints quads, terms, named graphs, file size and the largest predicates.
  --check   also run SQLite's integrity check; exit status 1 unless it says ok
)";

constexpr const char* kQueryUsage =
    R"(usage: rkg query --db PATH [--format table|json|xml|csv|tsv] [--union-default-graph]
                 [--explain] 'SPARQL' | --file FILE.rq

Runs a SPARQL query on a snapshot of the store and prints the answer (default: an aligned
table; CONSTRUCT/DESCRIBE answers as N-Triples, or --format ttl|nt|nq|trig). --explain
prints the algebra, the optimized algebra and the physical plan instead.
)";

struct Args {
  std::map<std::string, std::string> opts;
  std::vector<std::string> positional;
  bool help = false;
};

Args parseArgs(int argc, char** argv, int from, const std::vector<std::string>& flags) {
  Args a;
  for (int i = from; i < argc; ++i) {
    std::string s = argv[i];
    if (s == "--help" || s == "-h") {
      a.help = true;
    } else if (s.rfind("--", 0) == 0 && s.size() > 2) {
      std::string name = s.substr(2);
      if (auto eq = name.find('='); eq != std::string::npos) {
        a.opts[name.substr(0, eq)] = name.substr(eq + 1);
      } else if (std::find(flags.begin(), flags.end(), name) != flags.end()) {
        a.opts[name] = "1";
      } else if (i + 1 < argc) {
        a.opts[name] = argv[++i];
      } else {
        throw std::runtime_error("option --" + name + " needs a value");
      }
    } else {
      a.positional.push_back(s);
    }
  }
  return a;
}

long peakRssKiB() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;
}

std::string requireDb(const Args& a) {
  auto it = a.opts.find("db");
  if (it == a.opts.end()) throw std::runtime_error("--db PATH is required");
  return it->second;
}

int cmdLoad(const Args& a) {
  if (a.help) return std::fputs(kLoadUsage, stdout), 0;
  std::string db = requireDb(a);
  if (a.positional.empty()) throw std::runtime_error("no input files (see rkg load --help)");
  LoadOptions lo;
  if (auto it = a.opts.find("format"); it != a.opts.end()) {
    lo.syntax = syntaxFromName(it->second);
    if (!lo.syntax) throw std::runtime_error("unknown format " + it->second);
  }
  if (auto it = a.opts.find("graph"); it != a.opts.end())
    lo.graph = it->second == "default" ? Term::iri("") : Term::iri(it->second);
  if (auto it = a.opts.find("base"); it != a.opts.end()) lo.baseIri = it->second;
  bool quiet = a.opts.count("quiet") > 0;
  // A store that does not exist yet is built under a temporary name without a journal and
  // renamed into place when complete: faster, and a crash leaves no half-built store.
  const bool fresh = !std::filesystem::exists(db);
  const std::string target = fresh ? db + ".loading" : db;
  if (fresh)
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      std::filesystem::remove(target + suffix);
  StoreOptions so;
  so.unjournaled = fresh;
  if (auto it = a.opts.find("page-size"); it != a.opts.end()) {
    const long size = std::atol(it->second.c_str());
    if (!isValidPageSize(size))
      throw std::runtime_error("--page-size is a power of two from 512 to 65536");
    so.pageSize = static_cast<int>(size);
  }
  auto store = std::make_unique<QuadStore>(target, so);
  auto t0 = std::chrono::steady_clock::now();
  auto secondsSince = [](auto t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  std::uint64_t totalStatements = 0, totalAdded = 0;
  for (const auto& file : a.positional) {
    if (!lo.syntax && file == "-") throw std::runtime_error("reading stdin needs --format");
    auto tf = std::chrono::steady_clock::now();
    if (!quiet)
      lo.progress = [&](std::uint64_t n) {
        double s = secondsSince(tf);
        std::fprintf(stderr, "\r%s: %llu statements, %.0f/s   ", file.c_str(),
                     static_cast<unsigned long long>(n), n / std::max(s, 1e-9));
      };
    LoadResult r;
    try {
      WriteTxn txn = store->write();
      BulkLoader loader(txn);
      loader.load(file, lo);
      r = loader.finish();
      txn.commit();
    } catch (const SyntaxError& e) {
      if (!quiet) std::fputs("\n", stderr);
      std::fprintf(stderr, "rkg load: %s:%u:%u: %s (%s)\n", file.c_str(), e.line, e.column,
                   e.what(), fresh ? "no store was created" : "nothing of this file was loaded");
      if (fresh) {
        store.reset();
        for (const char* suffix : {"", "-wal", "-shm", "-journal"})
          std::filesystem::remove(target + suffix);
      }
      return 1;
    }
    totalStatements += r.statements;
    totalAdded += r.added;
    if (!quiet) {
      double s = secondsSince(tf);
      std::fprintf(stderr, "\r%s: %llu statements (%llu new quads) in %.2f s, %.0f statements/s\n",
                   file.c_str(), static_cast<unsigned long long>(r.statements),
                   static_cast<unsigned long long>(r.added), s, r.statements / std::max(s, 1e-9));
    }
  }
  if (fresh) {
    store->makeDurable();
    store.reset();
    std::filesystem::rename(target, db);
  }
  double s = secondsSince(t0);
  std::fprintf(stderr,
               "loaded %llu statements (%llu new quads) in %.2f s: %.0f triples/s, peak RSS %ld "
               "MiB\n",
               static_cast<unsigned long long>(totalStatements),
               static_cast<unsigned long long>(totalAdded), s, totalStatements / std::max(s, 1e-9),
               peakRssKiB() / 1024);
  return 0;
}

int cmdDump(const Args& a) {
  if (a.help) return std::fputs(kDumpUsage, stdout), 0;
  std::string db = requireDb(a);
  RdfSyntax syntax = RdfSyntax::NQuads;
  if (auto it = a.opts.find("format"); it != a.opts.end()) {
    auto s = syntaxFromName(it->second);
    if (!s) throw std::runtime_error("unknown format " + it->second);
    syntax = *s;
  }
  std::FILE* out = stdout;
  if (auto it = a.opts.find("out"); it != a.opts.end()) {
    out = std::fopen(it->second.c_str(), "wb");
    if (!out) throw std::runtime_error("cannot write " + it->second + ": " + std::strerror(errno));
  }
  StoreOptions so;
  so.readOnly = true;
  QuadStore store(db, so);
  ReadTxn txn = store.read();
  std::vector<TermId> graphs;
  if (auto it = a.opts.find("graph"); it != a.opts.end()) {
    if (it->second == "default") {
      graphs.push_back(kDefaultGraph);
    } else {
      auto g = txn.lookup(Term::iri(it->second));
      if (!g || !txn.graphExists(*g)) throw std::runtime_error("no graph " + it->second);
      graphs.push_back(*g);
    }
  } else {
    graphs.push_back(kDefaultGraph);
    for (TermId g : txn.namedGraphs()) graphs.push_back(g);
  }
  RdfWriter writer(
      syntax, [&](std::string_view chunk) { std::fwrite(chunk.data(), 1, chunk.size(), out); });
  for (TermId g : graphs) {
    Term gt = g == kDefaultGraph ? Term{} : txn.decode(g);
    QuadPattern pat;
    pat.g = g;
    QuadCursor c = txn.scan(pat);
    Quad q;
    while (c.next(q)) {
      Term s = txn.decode(q.s), p = txn.decode(q.p), o = txn.decode(q.o);
      writer.write(s.view(), p.view(), o.view(), gt.view());
    }
  }
  writer.finish();
  if (out != stdout) std::fclose(out);
  return 0;
}

int cmdStats(const Args& a) {
  if (a.help) return std::fputs(kStatsUsage, stdout), 0;
  StoreOptions so;
  so.readOnly = true;
  QuadStore store(requireDb(a), so);
  ReadTxn txn = store.read();
  StoreStats s = txn.stats();
  std::printf(
      "quads         %llu\nterms         %llu\nnamed graphs  %llu\nfile bytes    %llu\n"
      "page size     %llu\n",
      static_cast<unsigned long long>(s.quads), static_cast<unsigned long long>(s.terms),
      static_cast<unsigned long long>(s.namedGraphs), static_cast<unsigned long long>(s.fileBytes),
      static_cast<unsigned long long>(s.pageSize));
  if (!s.predicates.empty()) std::printf("\npredicate quads subjects objects\n");
  size_t shown = 0;
  for (const auto& p : s.predicates) {
    if (shown++ == 20) break;
    std::printf("%s %llu %llu %llu\n", toNTriples(txn.decode(p.p)).c_str(),
                static_cast<unsigned long long>(p.quads),
                static_cast<unsigned long long>(p.subjects),
                static_cast<unsigned long long>(p.objects));
  }
  if (a.opts.count("check")) {
    std::string result = txn.integrityCheck();
    std::printf("\nintegrity     %s\n", result.c_str());
    return result == "ok" ? 0 : 1;
  }
  return 0;
}

/// Writes a SELECT/ASK answer as columns padded to their widest value.
void printTable(const rkg::query::results::QueryResult& r) {
  if (r.boolean) {
    std::printf("%s\n", *r.boolean ? "true" : "false");
    return;
  }
  const auto& t = r.table;
  std::vector<std::vector<std::string>> cells;
  std::vector<std::size_t> width;
  for (const auto& v : t.variables) width.push_back(v.size() + 1);
  for (const auto& row : t.rows) {
    auto& line = cells.emplace_back();
    for (std::size_t i = 0; i < row.size(); ++i) {
      line.push_back(row[i] ? toNTriples(*row[i]) : "");
      width[i] = std::max(width[i], line.back().size());
    }
  }
  auto print = [&](const std::vector<std::string>& line) {
    std::string out;
    for (std::size_t i = 0; i < line.size(); ++i) {
      out += line[i];
      if (i + 1 < line.size()) out += std::string(width[i] - line[i].size() + 2, ' ');
    }
    std::printf("%s\n", out.c_str());
  };
  std::vector<std::string> header;
  for (const auto& v : t.variables) header.push_back("?" + v);
  print(header);
  for (const auto& line : cells) print(line);
  std::fprintf(stderr, "%zu row%s\n", cells.size(), cells.size() == 1 ? "" : "s");
}

int cmdQuery(const Args& a) {
  if (a.help) return std::fputs(kQueryUsage, stdout), 0;
  std::string db = requireDb(a);
  std::string text;
  if (auto it = a.opts.find("file"); it != a.opts.end()) {
    std::ifstream in(it->second);
    if (!in) throw std::runtime_error("cannot read " + it->second);
    text.assign(std::istreambuf_iterator<char>(in), {});
  } else if (a.positional.size() == 1) {
    text = a.positional[0];
  } else {
    throw std::runtime_error("give one query (see rkg query --help)");
  }
  if (!std::filesystem::exists(db)) throw std::runtime_error("no store at " + db);
  StoreOptions so;
  so.readOnly = true;
  QuadStore store(db, so);
  auto snap = store.read();
  rkg::query::QueryEngine engine;
  rkg::query::QueryOptions qo;
  qo.unionDefaultGraph = a.opts.count("union-default-graph") > 0;
  if (a.opts.count("explain")) {
    std::fputs(engine.explain(snap, text, qo).c_str(), stdout);
    return 0;
  }
  std::string format = a.opts.count("format") ? a.opts.at("format") : "table";
  auto syntax = syntaxFromName(format);
  auto chunk = [](std::string_view c) { std::fwrite(c.data(), 1, c.size(), stdout); };
  RdfWriter triples(syntax.value_or(RdfSyntax::NTriples), chunk);
  auto tripleFn = [&](const TermView& s, const TermView& p, const TermView& o) {
    triples.write(s, p, o);
  };
  if (format == "table" || syntax) {
    rkg::query::results::TableBuilder table;
    rkg::query::WriterSink sink(table, tripleFn);
    auto st = engine.execute(snap, text, qo, sink);
    if (st.form == rkg::query::QueryForm::Construct || st.form == rkg::query::QueryForm::Describe)
      triples.finish();
    else
      printTable(table.result());
    return 0;
  }
  auto writer = rkg::query::results::makeWriter(format, chunk);
  if (!writer) throw std::runtime_error("unknown format " + format);
  rkg::query::WriterSink sink(*writer, tripleFn);
  auto st = engine.execute(snap, text, qo, sink);
  if (st.form == rkg::query::QueryForm::Construct || st.form == rkg::query::QueryForm::Describe)
    triples.finish();
  return 0;
}

#if RKG_WITH_EXECUTOR
constexpr const char* kSimulateUsage =
    R"(usage: rkg simulate SCENARIO.json [--sim kinematic|mujoco] [--mode waypoint|velocity]
                    [--seed N] [--db PATH]
                    [--record DIR] [--tick-rate HZ] [--max-ticks N] [--id TASK_ID]

Runs a scenario (executor/control/scenarios/*.json) as a task: its script becomes a behaviour
tree of robot action nodes, stored as a task graph and run by the same executor, event writer
and quad store as rkgd, on a virtual clock (1 Hz ticks by default; between ticks the simulated
Gen3 runs its control steps at 1 kHz). Prints one JSON object: success (the task succeeded and
the scenario's expectation holds), state, task IRI, virtual seconds, ticks, simulator steps,
history quads, constraint events, and each action node's status, reason and final errors.
  --db PATH       keep the task graph, its tick history and (on success) its experience in
                  this store (default: a temporary store, removed afterwards)
  --sim NAME      the simulator (default: mujoco where its driver is built, else kinematic;
                  the JSON's "simulator" says which ran)
  --mode M        override the scenario's control mode
  --seed N        N > 0 randomises object poses and image noise
  --record DIR    save every camera frame as DIR/NNNNN.png
Exit status 0 when the scenario succeeded.
)";

int cmdSimulate(const Args& a) {
  if (a.help) return std::fputs(kSimulateUsage, stdout), 0;
  if (a.positional.size() != 1) throw std::runtime_error("one SCENARIO.json is needed");
  rkg::executor::control::Scenario scenario =
      rkg::executor::control::Scenario::load(a.positional[0]);
  rkg::executor::robot::SimulateOptions so;
  if (auto it = a.opts.find("mode"); it != a.opts.end()) {
    so.mode = rkg::executor::control::parseControlMode(it->second);
    if (!so.mode) throw std::runtime_error("--mode is waypoint or velocity");
  }
  if (auto it = a.opts.find("sim"); it != a.opts.end()) {
    if (!rkg::drivers::driverAvailable(it->second))
      throw std::runtime_error("--sim " + it->second +
                               ": not available (drivers: " + rkg::drivers::driverHelp() + ")");
    so.driver = it->second;
  }
  if (auto it = a.opts.find("seed"); it != a.opts.end())
    so.seed = static_cast<unsigned>(std::stoul(it->second));
  if (auto it = a.opts.find("record"); it != a.opts.end()) {
    std::filesystem::create_directories(it->second);
    so.recordDir = it->second;
  }
  if (auto it = a.opts.find("tick-rate"); it != a.opts.end()) {
    so.tickRate = std::stod(it->second);
    if (!(so.tickRate > 0) || so.tickRate > 1000)
      throw std::runtime_error("--tick-rate is in (0, 1000]");
  }
  if (auto it = a.opts.find("max-ticks"); it != a.opts.end()) so.maxTicks = std::stoull(it->second);
  if (auto it = a.opts.find("id"); it != a.opts.end()) so.taskId = it->second;
  so.scenesDir = rkg::executor::control::defaultScenesDir();
  std::filesystem::path temp;
  std::string db;
  if (auto it = a.opts.find("db"); it != a.opts.end()) {
    db = it->second;
    if (auto dir = std::filesystem::path(db).parent_path(); !dir.empty())
      std::filesystem::create_directories(dir);
  } else {
    temp = std::filesystem::temp_directory_path() / ("rkg-simulate-" + std::to_string(::getpid()));
    std::filesystem::create_directories(temp);
    db = (temp / "simulate.db").string();
  }
  rkg::executor::robot::SimulateResult r;
  {
    rkg::storage::QuadStore store(db);
    try {
      r = rkg::executor::robot::simulateScenario(scenario, store, so);
    } catch (...) {
      if (!temp.empty()) std::filesystem::remove_all(temp);
      throw;
    }
  }
  if (!temp.empty()) std::filesystem::remove_all(temp);
  std::printf("%s\n", r.toJson().c_str());
  return r.success ? 0 : 1;
}

#endif

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  std::string cmd = argv[1];
  try {
    if (cmd == "load") return cmdLoad(parseArgs(argc, argv, 2, {"quiet"}));
    if (cmd == "dump") return cmdDump(parseArgs(argc, argv, 2, {}));
    if (cmd == "stats") return cmdStats(parseArgs(argc, argv, 2, {"check"}));
    if (cmd == "outbox") {
      Args a = parseArgs(argc, argv, 2, {});
      if (a.help) return std::fputs("usage: rkg outbox --db PATH [--rows N]\n", stdout), 0;
      auto rows = a.opts.find("rows");
      return rkg::server::upstream::printOutbox(
          requireDb(a), rows == a.opts.end() ? 0 : std::stoul(rows->second));
    }
    if (cmd == "backup" || cmd == "prune") {
      const std::vector<std::string> rest(argv + 2, argv + argc);
      return cmd == "backup" ? rkg::server::backupMain(rest) : rkg::server::pruneMain(rest);
    }
    if (cmd == "query")
      return cmdQuery(parseArgs(argc, argv, 2, {"explain", "union-default-graph"}));
#if RKG_WITH_EXECUTOR
    if (cmd == "simulate") return cmdSimulate(parseArgs(argc, argv, 2, {}));
    if (cmd == "specify") return rkg::executor::specify::specifyMain(argc - 1, argv + 1);
#else
    if (cmd == "simulate" || cmd == "specify") {
      std::fprintf(stderr, "rkg %s: this rkg is built without the executor (RKG_ONLY)\n",
                   cmd.c_str());
      return 2;
    }
#endif
    std::fprintf(stderr, "rkg: unknown command %s\n%s", cmd.c_str(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rkg %s: %s\n", cmd.c_str(), e.what());
    return 1;
  }
}
