// SPDX-License-Identifier: MIT
// Reproduces the paper's Table I: recall of the constraint set per task context for the
// symbolic, canonicalizing, image-based and combined methods on ontology/kb/evaluation.trig.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "executor/specify/specifier.h"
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

}  // namespace

int main(int argc, char** argv) {
  std::string kbDir = RKG_SPECIFY_KB_DIR;
  bool verbose = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--kb" && i + 1 < argc) kbDir = argv[++i];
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
  }
  std::filesystem::remove_all(dir);
  return status;
}
