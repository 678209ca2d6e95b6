// SPDX-License-Identifier: MIT
// W3C SPARQL 1.1 query-evaluation runner: loads each test's data into a fresh store, runs
// the query through the engine and compares with the expected results as the suites require.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "query/engine.h"
#include "query/parse/parser.h"
#include "query/results/compare.h"
#include "query/results/reader.h"
#include "storage/bulk_loader.h"
#include "storage/isomorphism.h"
#include "storage/rdf_syntax.h"
#include "tests/conformance/sparql/manifest.h"
#include "tests/conformance/sparql_eval/rdf_xml.h"

namespace fs = std::filesystem;
using namespace rkg;
using namespace rkg::conformance;
using rkg::storage::TermId;

namespace {

enum class Status { Pass, Fail, Skip };

struct Outcome {
  Status status;
  std::string message;
};

bool verbose = false;
constexpr std::string_view kSd = "http://www.w3.org/ns/sparql-service-description#";

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A store file that disappears with its WAL files at scope exit.
class ScratchStore {
 public:
  ScratchStore() {
    static int n = 0;
    path_ = (fs::temp_directory_path() /
             ("rkg-eval-" + std::to_string(::getpid()) + "-" + std::to_string(n++) + ".db"))
                .string();
    remove();
  }
  ~ScratchStore() { remove(); }
  const std::string& path() const { return path_; }

 private:
  void remove() {
    for (const char* s : {"", "-wal", "-shm", "-journal"}) fs::remove(path_ + s);
  }
  std::string path_;
};

std::string local(std::string_view iri) {
  return std::string(iri.substr(iri.find_last_of("#/") + 1));
}

// Why a test cannot run here, or empty.
std::string skipReason(const TestEntry& t) {
  const std::string type = local(t.type);
  if (type == "ProtocolTest" || type == "GraphStoreProtocolTest" ||
      type == "ServiceDescriptionTest")
    return "protocol test: needs an HTTP endpoint";
  if (type == "UpdateEvaluationTest") return "update evaluation: not a query-evaluation test";
  if (type.find("Syntax") != std::string::npos) return "syntax test: see rkg_sparql_conformance";
  if (type != "QueryEvaluationTest" && type != "CSVResultFormatTest")
    return "unknown test type " + type;
  if (!t.action || !t.graph) return "test has no action";
  for (const auto* node : {&*t.action, &t.node}) {
    if (t.graph->object(*node, std::string(kSd) + "entailmentRegime")) return "entailment regime";
    if (t.graph->object(*node, std::string(kQt) + "serviceData")) return "SERVICE: federation";
  }
  if (t.graph->object(*t.action, std::string(kSd) + "entailmentRegime") ||
      t.graph->object(t.node, std::string(kMf) + "requires"))
    return "needs a feature this engine does not claim";
  return {};
}

void load(storage::WriteTxn& txn, const std::string& url, std::optional<storage::Term> graph) {
  fs::path file = urlToPath(url);
  if (file.extension() == ".rdf") {
    TermId g = graph ? txn.intern(*graph) : storage::kDefaultGraph;
    parseRdfXmlFile(file.string(), url,
                    [&](const storage::Term& s, const storage::Term& p, const storage::Term& o) {
                      txn.insert({txn.intern(s), txn.intern(p), txn.intern(o), g});
                    });
    return;
  }
  storage::BulkLoader loader(txn);
  storage::LoadOptions lo;
  lo.syntax = storage::syntaxFromExtension(file.string());
  if (!lo.syntax) throw std::runtime_error("unsupported data syntax: " + file.string());
  lo.graph = std::move(graph);
  lo.baseIri = url;
  loader.load(file.string(), lo);
  loader.finish();
}

Outcome runQueryTest(const TestEntry& t, const query::QueryEngine& engine) {
  const ManifestGraph& g = *t.graph;
  auto queryNode = g.object(*t.action, std::string(kQt) + "query");
  if (!queryNode || !queryNode->isIri()) return {Status::Fail, "no qt:query"};
  if (!t.result) return {Status::Fail, "no mf:result"};
  std::string text = readFile(urlToPath(queryNode->value));

  ScratchStore scratch;
  storage::QuadStore store(scratch.path());
  {
    auto txn = store.write();
    for (const auto& d : g.objects(*t.action, std::string(kQt) + "data")) load(txn, d.value, {});
    for (const auto& d : g.objects(*t.action, std::string(kQt) + "graphData"))
      load(txn, d.value, storage::Term::iri(d.value));
    txn.analyze();
    txn.commit();
  }
  auto snap = store.read();
  storage::StoreStats stats = snap.stats();

  query::QueryOptions options;
  options.baseIri = queryNode->value;
  options.statistics = &stats;
  options.deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  query::CollectingSink sink;
  try {
    engine.execute(snap, text, options, sink);
  } catch (const std::exception& e) {
    return {Status::Fail, std::string("error: ") + e.what()};
  }

  fs::path resultFile = urlToPath(t.result->value);
  std::string ext = resultFile.extension().string();
  if (sink.isGraph()) {
    // CONSTRUCT / DESCRIBE: the expected graph, up to blank-node renaming.
    std::vector<storage::TermQuad> expected, actual;
    auto syntax = storage::syntaxFromExtension(resultFile.string());
    if (!syntax) return {Status::Skip, "expected graph in an unsupported syntax (" + ext + ")"};
    storage::parseFile(resultFile.string(), storage::ParseOptions{*syntax, t.result->value, ""},
                       [&](const storage::TermView& s, const storage::TermView& p,
                           const storage::TermView& o, const storage::TermView&) {
                         expected.push_back({storage::Term::fromView(s),
                                             storage::Term::fromView(p),
                                             storage::Term::fromView(o),
                                             {}});
                       });
    for (const auto& tr : sink.triples()) actual.push_back({tr[0], tr[1], tr[2], {}});
    std::string why;
    if (storage::isomorphic(expected, actual, &why)) return {Status::Pass, {}};
    return {Status::Fail, "graph differs: " + why};
  }
  query::results::QueryResult expected;
  try {
    expected = query::results::readResultsFile(resultFile.string(), t.result->value);
  } catch (const std::exception& e) {
    return {Status::Fail, std::string("cannot read expected results: ") + e.what()};
  }
  bool ordered = !query::parse::parseQuery(text, {queryNode->value, {}}).orderBy.empty();
  auto format = query::results::formatFromExtension(resultFile.string());
  auto copts =
      query::results::compareOptionsFor(format.value_or(query::results::Format::Json), ordered);
  copts.numericByValue = true;  // computed numbers: the suites' lexical forms disagree
  std::string why;
  if (query::results::equivalent(expected, sink.result(), copts, &why)) return {Status::Pass, {}};
  if (verbose)
    why += "\n--- actual:\n" +
           query::results::serialize(sink.result(), query::results::Format::Tsv) +
           "--- expected:\n" + query::results::serialize(expected, query::results::Format::Tsv);
  return {Status::Fail, why};
}

struct Counts {
  int pass = 0, fail = 0, skip = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> inputs;
  bool listSkips = true;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--verbose") {
      verbose = true;
    } else if (a == "--quiet-skips") {
      listSkips = false;
    } else if (a.rfind("--", 0) == 0) {
      std::cerr << "usage: rkg_sparql_eval [--verbose] [--quiet-skips] MANIFEST_OR_FOLDER...\n";
      return 2;
    } else {
      inputs.push_back(a);
    }
  }
  if (inputs.empty()) {
    std::cerr << "usage: rkg_sparql_eval [--verbose] [--quiet-skips] MANIFEST_OR_FOLDER...\n";
    return 2;
  }
  query::QueryEngine engine;
  std::map<std::string, Counts> perFolder;
  std::vector<std::string> failures, skips;
  Counts total;
  for (const auto& input : inputs) {
    ManifestSet set(input);
    for (const auto& file : set.files()) {
      std::string folder = file.path.parent_path().filename().string();
      for (const auto& t : file.tests) {
        Outcome o;
        std::string reason = skipReason(t);
        if (!reason.empty()) {
          o = {Status::Skip, reason};
        } else {
          try {
            o = runQueryTest(t, engine);
          } catch (const std::exception& e) {
            o = {Status::Fail, std::string("runner error: ") + e.what()};
          }
        }
        Counts& c = perFolder[folder];
        std::string label = folder + "/" + t.name;
        switch (o.status) {
          case Status::Pass:
            ++c.pass;
            ++total.pass;
            break;
          case Status::Fail:
            ++c.fail;
            ++total.fail;
            failures.push_back(label + ": " + o.message);
            break;
          case Status::Skip:
            ++c.skip;
            ++total.skip;
            skips.push_back(label + ": " + o.message);
            break;
        }
      }
    }
  }
  if (listSkips) {
    std::cout << "Skipped:\n";
    for (const auto& s : skips) std::cout << "  " << s << "\n";
  }
  std::cout << "Failures:\n";
  for (const auto& f : failures) std::cout << "  " << (verbose ? f : f.substr(0, 600)) << "\n";
  std::cout << "\nfolder                       pass  fail  skip\n";
  for (const auto& [folder, c] : perFolder) {
    std::string name = folder;
    name.resize(28, ' ');
    std::cout << name << " " << c.pass << "\t" << c.fail << "\t" << c.skip << "\n";
  }
  std::cout << "TOTAL                        " << total.pass << "\t" << total.fail << "\t"
            << total.skip << "\n";
  return total.fail == 0 ? 0 : 1;
}
