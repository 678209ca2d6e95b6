// SPDX-License-Identifier: MIT
// Reproduces the paper's Table I: recall of the constraint set per task context for the
// symbolic, canonicalizing, image-based and combined methods, on ontology/kb/evaluation.trig
// (12 demonstrations with camera frames) and on tests/bench/specify/contexts.tsv (68 contexts
// in six categories whose ground truth is the geometry of the object, none used to build the
// knowledge base). WordNet's nouns are loaded when /usr/share/wordnet has them.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "executor/specify/specifier.h"
#include "executor/specify/wordnet.h"
#include "storage/bulk_loader.h"

namespace {

using rkg::executor::specify::Method;

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr const char* kSymbolicThenImage = "Symb.->image";

struct Item {
  std::string task, graph, context, category, scene, truth;
  unsigned seed = 0;
};

/// The contexts of contexts.tsv: recall of the constraint types the geometry calls for, per
/// category and method. Returns 1 when a canonicalizing or combined recall is below 95%.
int evaluateContexts(const rkg::executor::specify::Specifier& specifier,
                     const rkg::storage::Snapshot& snap, const std::string& file, bool verbose,
                     std::map<std::string, std::string>& geometry) {
  std::ifstream in(file);
  if (!in) {
    std::cerr << "cannot read " << file << "\n";
    return 1;
  }
  struct Context {
    std::string category, geometry, context;
  };
  std::vector<Context> contexts;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string x; std::getline(ls, x, '\t');) f.push_back(x);
    if (f.size() >= 3 && f[0] == "geometry") {
      geometry[f[1]] = f[2];
    } else if (f.size() == 3) {
      contexts.push_back({f[0], f[1], f[2]});
    } else {
      std::cerr << file << ": bad line: " << line << "\n";
      return 1;
    }
  }
  // The objects the knowledge base's experiences use, to count the contexts about others.
  std::set<std::string> kbLabels;
  {
    const auto t = specifier.select(
        snap,
        "PREFIX kgs: <https://w3id.org/rkg/kgs#> PREFIX rdfs: "
        "<http://www.w3.org/2000/01/rdf-schema#> SELECT DISTINCT ?l WHERE { GRAPH ?g { ?t a "
        "kgs:Task ; kgs:usesObject ?o . ?o rdfs:label ?l } FILTER(STRSTARTS(STR(?g), "
        "\"https://w3id.org/rkg/graph/kb/\")) }");
    for (const auto& r : t.rows) kbLabels.insert(rkg::executor::specify::lowerCase(r[0]->value));
  }
  const std::vector<std::pair<Method, std::string>> methods{{Method::Symbolic, "Symbolic"},
                                                            {Method::Canonical, "Symb.+canon."},
                                                            {Method::Combined, "Combined"}};
  std::map<std::string, std::map<std::string, std::pair<int, int>>> recall;
  std::map<std::string, int> absent;
  std::vector<std::string> order;
  for (const Context& c : contexts) {
    if (std::find(order.begin(), order.end(), c.category) == order.end())
      order.push_back(c.category);
    const bool move =
        rkg::executor::specify::parseContext(c.context, {}).action == std::string("Move");
    const std::string truth = geometry.at(c.geometry) + (move ? "," + geometry.at("place") : "");
    for (const auto& [m, name] : methods) {
      rkg::executor::specify::SpecifyRequest req;
      req.context = c.context;
      req.method = m;
      const auto spec = specifier.specify(snap, req);
      const std::string types =
          spec.found ? spec.signature.substr(spec.signature.find(':') + 1) : std::string();
      const bool hit = spec.found && types == truth;
      auto& cell = recall[c.category][name];
      cell.first += hit ? 1 : 0;
      cell.second += 1;
      if (m == Method::Canonical && !spec.parsed.mentions.empty() &&
          kbLabels.count(spec.parsed.mentions.front()) == 0)
        ++absent[c.category];
      if (verbose || (!hit && m != Method::Symbolic)) {
        std::string route;
        if (!spec.concepts.empty())
          route = spec.concepts.front().via +
                  (spec.concepts.front().route.empty() ? "" : ": " + spec.concepts.front().route);
        std::cout << "  " << (hit ? "ok  " : "MISS") << " " << name << " \"" << c.context << "\" ("
                  << c.geometry << "): truth " << truth << ", got "
                  << (spec.found ? types : "nothing") << (route.empty() ? "" : " via " + route)
                  << "\n";
      }
    }
  }
  // The paper's categories are coarser: food, marker pens, utility objects (cans, mugs, ...).
  const std::map<std::string, std::pair<std::string, std::string>> paper{
      {"food", {"77.8%", "100%"}}, {"pens and markers", {"100%", "100%"}}};
  std::cout << "\nTable I on " << std::filesystem::path(file).filename().string() << " ("
            << contexts.size()
            << " contexts; ground truth from the object's geometry; no camera frames, the "
               "simulator has no models of most of these objects: no image column)\n";
  std::printf("%-18s %4s %7s", "Category", "n", "not in KB");
  for (const auto& [m, name] : methods) std::printf(" %13s", name.c_str());
  std::printf(" %12s %10s\n", "paper Symb.", "paper CLIP");
  int status = 0;
  for (const std::string& cat : order) {
    const auto& row = recall[cat];
    std::printf("%-18s %4d %9d", cat.c_str(), row.begin()->second.second, absent[cat]);
    for (const auto& [m, name] : methods) {
      const auto [hits, total] = row.at(name);
      std::printf(" %12.1f%%", 100.0 * hits / total);
      if (m != Method::Symbolic && hits < 0.95 * total) status = 1;
    }
    const auto p = paper.find(cat);
    const std::pair<std::string, std::string> utility{"100% (utility)", "100%"};
    const auto& pv = p == paper.end() ? utility : p->second;
    std::printf(" %12s %10s\n", pv.first.c_str(), pv.second.c_str());
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  std::string kbDir = RKG_SPECIFY_KB_DIR;
  std::string contextsFile = std::string(RKG_SPECIFY_BENCH_DIR) + "/contexts.tsv";
  std::string newUserFile = std::string(RKG_SPECIFY_BENCH_DIR) + "/new_user.tsv";
  bool verbose = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--kb" && i + 1 < argc) kbDir = argv[++i];
    if (a == "--contexts" && i + 1 < argc) contextsFile = argv[++i];
    if (a == "--new-user" && i + 1 < argc) newUserFile = argv[++i];
    if (a == "-v" || a == "--verbose") verbose = true;
  }
  const auto dir =
      std::filesystem::temp_directory_path() / ("rkg_specify_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  int status = 0;
  {
    rkg::storage::QuadStore store((dir / "kb.db").string());
    rkg::executor::specify::SpecifierConfig config;
    config.scenesDir = RKG_SPECIFY_SCENES_DIR;
    rkg::executor::specify::loadKnowledgeBase(store, kbDir, config);
    const auto wn = rkg::executor::specify::ensureWordNet(
        store, rkg::executor::specify::defaultWordNetDir(), "https://w3id.org/rkg/graph/wordnet");
    std::cout << "WordNet: " << wn.synsets << " noun synsets ("
              << (wn.quads > 0 ? "loaded" : "absent: canonicalization uses the DBpedia slice only")
              << ")\n";
    {
      auto txn = store.write();
      rkg::storage::BulkLoader loader(txn);
      rkg::storage::LoadOptions o;
      o.syntax = rkg::storage::RdfSyntax::TriG;
      loader.loadString(readFile(kbDir + "/evaluation.trig"), o);
      loader.finish();
      txn.commit();
    }
    const rkg::executor::specify::Specifier specifier(config);
    const rkg::executor::task::TaskGraphCodec codec;
    const auto snap = store.read();

    // The evaluation demonstrations and their ground truth (their own trees).
    const auto table = specifier.select(
        snap,
        "PREFIX kgs: <https://w3id.org/rkg/kgs#> PREFIX kb: <https://w3id.org/rkg/kb#> "
        "PREFIX rdfs: <http://www.w3.org/2000/01/rdf-schema#> "
        "SELECT ?g ?task ?context ?category ?scene ?seed WHERE { GRAPH ?g { ?task a kgs:Task ; "
        "kgs:hasContext ?c ; kb:taskCategory ?category ; kb:initialFrame ?f . ?c rdfs:label "
        "?context . ?f kb:sceneFile ?scene ; kb:sceneSeed ?seed } "
        "FILTER(STRSTARTS(STR(?g), \"https://w3id.org/rkg/graph/eval/\")) } ORDER BY ?task");
    std::vector<Item> items;
    for (const auto& r : table.rows) {
      Item it;
      it.graph = r[0]->value;
      it.task = r[1]->value;
      it.context = r[2]->value;
      it.category = r[3]->value.substr(r[3]->value.find('#') + 1);
      it.scene = r[4]->value;
      it.seed = static_cast<unsigned>(std::stoul(r[5]->value));
      const auto d = codec.fromRdf(specifier.graphTriples(snap, it.graph));
      it.truth = rkg::executor::specify::constraintSignature(d.combination, *d.tree);
      items.push_back(std::move(it));
    }
    std::cout << "evaluation demonstrations: " << items.size() << "\n";

    const std::vector<std::pair<Method, std::string>> methods{{Method::Symbolic, "Symbolic"},
                                                              {Method::Canonical, "Symb.+canon."},
                                                              {Method::Image, "Image (hist+ORB)"},
                                                              {Method::Combined, "Combined"}};
    // category -> method -> (hits, total)
    std::map<std::string, std::map<std::string, std::pair<int, int>>> recall;
    for (const Item& it : items) {
      const cv::Mat frame = specifier.renderFrame(it.scene, it.seed);
      std::optional<bool> symbolicHit, imageHit;
      for (const auto& [m, name] : methods) {
        rkg::executor::specify::SpecifyRequest req;
        req.context = it.context;
        req.method = m;
        req.image = frame;
        req.taskIri = it.task + "_new";
        const auto spec = specifier.specify(snap, req);
        const bool hit = spec.found && spec.signature == it.truth;
        auto& cell = recall[it.category][name];
        cell.first += hit ? 1 : 0;
        cell.second += 1;
        if (m == Method::Symbolic && spec.found) symbolicHit = hit;
        if (m == Method::Image) imageHit = hit;
        if (verbose || !hit)
          std::cout << "  " << (hit ? "ok  " : "MISS") << " " << name << " \"" << it.context
                    << "\" (" << it.scene << " seed " << it.seed << "): truth " << it.truth
                    << ", got " << (spec.found ? spec.signature : "nothing") << " via " << spec.path
                    << (spec.chosen.empty() ? "" : " from " + spec.chosen) << "\n";
      }
      // The paper's suggestion without a taxonomy: symbolic, the image when symbolic finds nothing.
      auto& composed = recall[it.category][kSymbolicThenImage];
      composed.first += symbolicHit.value_or(imageHit.value_or(false)) ? 1 : 0;
      composed.second += 1;
    }

    const std::map<std::string, std::pair<std::string, std::string>> paper{
        {"MoveAndGrasp_Food", {"77.8%", "100%"}},
        {"MoveAndGrasp_MarkerPen", {"100%", "100%"}},
        {"MoveAndGrasp_Utility", {"100%", "100%"}}};
    std::cout << "\nTable I: recall of the constraint set (measured | paper)\n";
    std::printf("%-24s %4s", "Task context", "n");
    for (const auto& [m, name] : methods) std::printf(" %18s", name.c_str());
    std::printf(" %18s", kSymbolicThenImage);
    std::printf(" %12s %10s\n", "paper Symb.", "paper CLIP");
    for (const auto& [cat, row] : recall) {
      std::printf("%-24s %4d", cat.c_str(), row.begin()->second.second);
      for (const auto& [m, name] : methods) {
        const auto [hits, total] = row.at(name);
        std::printf(" %17.1f%%", 100.0 * hits / total);
        if ((m == Method::Canonical || m == Method::Combined) && hits != total) status = 1;
      }
      const auto [sh, st] = row.at(kSymbolicThenImage);
      std::printf(" %17.1f%%", 100.0 * sh / st);
      const auto p = paper.find(cat);
      std::printf(" %12s %10s\n", p == paper.end() ? "-" : p->second.first.c_str(),
                  p == paper.end() ? "-" : p->second.second.c_str());
    }
    std::cout
        << "(the paper has no canonicalizing or combined column; its CLIP column is the image "
           "baseline)\n";
    std::map<std::string, std::string> geometry;  // class -> constraint types
    if (evaluateContexts(specifier, snap, contextsFile, verbose, geometry) != 0) status = 1;
    std::cout << "\nContexts tried as a new user would (" << newUserFile
              << ": objects in neither the knowledge base nor the evaluation set):\n";
    evaluateContexts(specifier, snap, newUserFile, true, geometry);
  }
  std::filesystem::remove_all(dir);
  return status;
}
