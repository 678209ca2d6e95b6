// SPDX-License-Identifier: MIT
// Tests of the WordNet lexicon: data.noun to RDF, morphy's noun rules, the climb from an unseen
// noun to the knowledge base's concepts, and canonicalization through it with the path in the
// explanation.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "executor/specify/context_parser.h"
#include "executor/specify/hook.h"
#include "executor/specify/specifier.h"
#include "executor/specify/wordnet.h"

namespace rkg::executor::specify {
namespace {

const std::string kKb = RKG_SPECIFY_KB_DIR;
const std::string kDbr = "http://dbpedia.org/resource/";
const std::string kWn = std::string(kWordNetNamespace);

std::filesystem::path tempDir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// A few synsets in data.noun's format (the offsets are made up): fruit > edible fruit > apple,
// edible fruit > citrus > tangerine, and a container branch.
const char* kMiniDataNoun =
    "  1 This software and database is being provided to you, the LICENSEE\n"
    "00000001 03 n 01 entity 0 002 ~ 00000002 n 0000 ~ 00000010 n 0000 | that which exists  \n"
    "00000002 13 n 02 edible_fruit 0 fruit 0 003 @ 00000001 n 0000 ~ 00000003 n 0000 ~ 00000004 "
    "n 0000 | edible reproductive body of a seed plant  \n"
    "00000003 13 n 01 apple 0 001 @ 00000002 n 0000 | fruit with red or yellow or green skin  \n"
    "00000004 13 n 01 citrus 0 002 @ 00000002 n 0000 ~ 00000005 n 0000 | a \"juicy\" fruit  \n"
    "00000005 13 n 02 tangerine 0 mandarin_orange 0 001 @ 00000004 n 0000 | deep orange  \n"
    "00000010 06 n 01 container 0 002 @ 00000001 n 0000 ~ 00000011 n 0000 | holds things  \n"
    "00000011 06 n 03 box 0 tin_box 0 case 0 001 @ 00000010 n 0000 | a container  \n";

TEST(WordNetConvert, SynsetsLemmasLinksAndGlossesAsSkos) {
  const auto dir = tempDir("rkg_wordnet_convert");
  { std::ofstream(dir / "data.noun") << kMiniDataNoun; }
  WordNetStats s;
  const std::string nt = convertWordNetNouns((dir / "data.noun").string(), &s);
  EXPECT_EQ(s.synsets, 7u);
  EXPECT_EQ(s.lemmas, 11u);
  EXPECT_EQ(s.hypernyms, 6u);
  EXPECT_EQ(s.hyponyms, 6u);
  const std::string skos = std::string(kSkosNamespace);
  auto has = [&](const std::string& line) { return nt.find(line) != std::string::npos; };
  EXPECT_TRUE(has("<" + kWn + "n00000005> <" + skos + "prefLabel> \"tangerine\"@en .\n"));
  EXPECT_TRUE(has("<" + kWn + "n00000005> <" + skos + "altLabel> \"mandarin orange\"@en .\n"));
  EXPECT_TRUE(has("<" + kWn + "n00000005> <" + skos + "broader> <" + kWn + "n00000004> .\n"));
  EXPECT_TRUE(has("<" + kWn + "n00000004> <" + skos + "narrower> <" + kWn + "n00000005> .\n"));
  EXPECT_TRUE(has("<" + kWn + "n00000004> <" + skos + "definition> \"a \\\"juicy\\\" fruit\"@en"));
  EXPECT_FALSE(has("LICENSEE"));

  // Loaded into its own graph; ensureWordNet does not load it twice.
  storage::QuadStore store((dir / "wn.db").string());
  const std::string graph = "https://w3id.org/rkg/graph/wordnet";
  const WordNetStats loaded = ensureWordNet(store, dir.string(), graph);
  EXPECT_EQ(loaded.quads, 7u + 11u + 6u + 6u + 7u + 1u);  // types, lemmas, links, glosses, source
  EXPECT_EQ(ensureWordNet(store, dir.string(), graph).quads, 0u);
  EXPECT_EQ(store.read().stats().quads, loaded.quads);

  // A malformed line is an error that names the file and line.
  { std::ofstream(dir / "bad") << "00000001 03 n 05 entity 0 | short\n"; }
  try {
    convertWordNetNouns((dir / "bad").string());
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad:1"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(WordNetConvert, MorphyNounForms) {
  auto has = [](const std::string& w, const std::string& f) {
    const auto v = nounForms(w);
    return std::find(v.begin(), v.end(), f) != v.end();
  };
  EXPECT_TRUE(has("tangerines", "tangerine"));
  EXPECT_TRUE(has("boxes", "box"));
  EXPECT_TRUE(has("berries", "berry"));
  EXPECT_TRUE(has("peaches", "peach"));
  EXPECT_TRUE(has("glasses", "glass"));
  EXPECT_TRUE(has("women", "woman"));
  EXPECT_EQ(nounForms("glass"), std::vector<std::string>{"glass"});
  EXPECT_EQ(nounForms("apple").front(), "apple");
}

TEST(WordNetConvert, ClimbOnMiniLexicon) {
  const auto dir = tempDir("rkg_wordnet_climb");
  { std::ofstream(dir / "data.noun") << kMiniDataNoun; }
  storage::QuadStore store((dir / "wn.db").string());
  const std::string graph = "https://w3id.org/rkg/graph/wordnet";
  loadWordNet(store, dir.string(), graph);
  query::QueryEngine engine;
  const auto snap = store.read();
  auto select = [&](const std::string& q) {
    query::CollectingSink sink;
    engine.execute(snap, q, {}, sink);
    return sink.result().table;
  };
  const WordNetClimber climber(
      select, graph, {{kWn + "n00000003", kDbr + "Apple"}, {kWn + "n00000011", kDbr + "Box"}});
  EXPECT_TRUE(climber.isNoun("tangerines"));
  EXPECT_TRUE(climber.isNoun("mandarin oranges"));
  EXPECT_FALSE(climber.isNoun("ripe"));

  const ConceptMatch m = climber.climb("ripe tangerines");
  EXPECT_EQ(m.via, "wordnet");
  EXPECT_EQ(m.heard, kWn + "n00000005");
  EXPECT_EQ(m.matched, kDbr + "Apple");
  const std::string broader = std::string(kSkosNamespace) + "broader";
  ASSERT_EQ(m.path.size(), 3u);
  EXPECT_EQ(m.path[0], (TaxonomyStep{kWn + "n00000005", broader, kWn + "n00000004"}));
  EXPECT_EQ(m.path[1], (TaxonomyStep{kWn + "n00000004", broader, kWn + "n00000002"}));
  EXPECT_EQ(m.path[2], (TaxonomyStep{kWn + "n00000003", broader, kWn + "n00000002"}));
  // (The fixture has no WordNet "entity" synset: every depth counts as 1.)
  EXPECT_EQ(m.route, "tangerine > citrus > edible fruit < apple (Apple; similarity 1.00)");

  // A mapped synset itself: no links. A synonym of it: the same.
  EXPECT_EQ(climber.climb("tin box").matched, kDbr + "Box");
  EXPECT_TRUE(climber.climb("case").path.empty());
  // A hypernym of a mapped synset: no link up, one down (the apple is one up, through entity).
  EXPECT_EQ(climber.climb("container").matched, kDbr + "Box");
  EXPECT_EQ(climber.climb("gizmo").via, "none");
  std::filesystem::remove_all(dir);
}

/// The bundled knowledge base and all of WordNet's nouns, loaded once.
class WordNetKbTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!std::filesystem::exists(defaultWordNetDir() + "/data.noun")) return;
    dir_ = new std::filesystem::path(tempDir("rkg_wordnet_kb"));
    store_ = new storage::QuadStore((*dir_ / "kb.db").string());
    const auto t0 = std::chrono::steady_clock::now();
    loaded_ = ensureKnowledgeBase(*store_, kKb);
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    specifier_ = new Specifier();
  }
  static void TearDownTestSuite() {
    delete specifier_;
    delete store_;
    if (dir_ != nullptr) std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  void SetUp() override {
    if (store_ == nullptr) GTEST_SKIP() << "no WordNet database in " << defaultWordNetDir();
  }
  Specification run(const std::string& context) const {
    SpecifyRequest r;
    r.context = context;
    r.method = Method::Canonical;
    const auto snap = store_->read();
    return specifier_->specify(snap, r);
  }
  static inline std::filesystem::path* dir_ = nullptr;
  static inline storage::QuadStore* store_ = nullptr;
  static inline Specifier* specifier_ = nullptr;
  static inline std::size_t loaded_ = 0;
  static inline double seconds_ = 0;
};

TEST_F(WordNetKbTest, AllNounSynsetsAreLoadedAtFirstUse) {
  const auto snap = store_->read();
  const auto t = specifier_->select(
      snap,
      "SELECT (COUNT(?s) AS ?n) WHERE { GRAPH <https://w3id.org/rkg/graph/wordnet> { ?s a "
      "<http://www.w3.org/2004/02/skos/core#Concept> } }");
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][0]->value, "82115");  // WordNet 3.0's noun synsets
  EXPECT_GT(loaded_, 450000u);
  std::cout << "knowledge base + WordNet nouns: " << loaded_ << " quads in " << seconds_ << " s\n";
  // Second use: nothing is loaded.
  EXPECT_EQ(ensureKnowledgeBase(*store_, kKb), 0u);
}

TEST_F(WordNetKbTest, UnseenFruitClimbsToTheApple) {
  const Specification s = run("grasp the tangerine");
  ASSERT_TRUE(s.found);
  ASSERT_EQ(s.concepts.size(), 1u);
  EXPECT_EQ(s.concepts[0].via, "wordnet");
  EXPECT_EQ(s.concepts[0].matched, kDbr + "Apple");
  EXPECT_NE(s.concepts[0].route.find("edible fruit"), std::string::npos) << s.concepts[0].route;
  EXPECT_FALSE(s.concepts[0].path.empty());
  EXPECT_EQ(s.signature, "Sequential:p2p");
  // The explanation carries the route and each skos:broader step.
  const auto triples = specifier_->explanationTriples(s, "https://w3id.org/rkg/kgr#task_w");
  bool route = false, step = false;
  for (const auto& t : triples.triples()) {
    route = route || (t.p.value == "https://w3id.org/rkg/kb#route" &&
                      t.o.value.find("tangerine >") != std::string::npos);
    step = step || (t.p.value == "http://www.w3.org/1999/02/22-rdf-syntax-ns#predicate" &&
                    t.o.value == std::string(kSkosNamespace) + "broader");
  }
  EXPECT_TRUE(route);
  EXPECT_TRUE(step);
}

TEST_F(WordNetKbTest, NounPhrasesPluralsAndOtherCategories) {
  // An adjective before the noun, a plural, a multi-word lemma.
  EXPECT_EQ(run("pick up the ripe tangerines").concepts.at(0).matched, kDbr + "Apple");
  const Specification jar = run("grasp the jar");
  ASSERT_TRUE(jar.found);
  EXPECT_EQ(jar.concepts.at(0).via, "wordnet");
  EXPECT_EQ(jar.signature, "Sequential:p2l,p2p") << jar.concepts.at(0).route;
  const Specification crayon = run("grasp the crayon");
  ASSERT_TRUE(crayon.found) << crayon.concepts.at(0).route;
  EXPECT_EQ(crayon.concepts.at(0).matched, kDbr + "Marker_pen") << crayon.concepts.at(0).route;
  // Senses are weighed by their rank: the hammer is the hand tool (sense 2), not a gunlock's.
  const Specification hammer = run("grasp the hammer");
  ASSERT_TRUE(hammer.found);
  EXPECT_EQ(hammer.concepts.at(0).heard, kWn + "n03481172") << hammer.concepts.at(0).route;
  EXPECT_EQ(hammer.signature, "Parallel:par,p2p");
  // Roles: a box is only ever a destination in the experiences, so grasping one climbs to a
  // grasped concept (box > container < can) instead of taking the pen-into-box experience.
  const Specification box = run("grasp the box");
  ASSERT_TRUE(box.found);
  EXPECT_EQ(box.concepts.at(0).matched, kDbr + "Drink_can") << box.concepts.at(0).route;
  // Too far apart: flamingo and every KB concept meet near the root (similarity < 0.5).
  EXPECT_FALSE(run("grasp the flamingo").found);
  // Known labels are not climbed.
  EXPECT_EQ(run("grasp the apple").concepts.at(0).via, "label");
  // Destinations climb too: a crate is a box.
  const Specification crate = run("move the apple to the crate");
  ASSERT_EQ(crate.concepts.size(), 2u);
  EXPECT_EQ(crate.concepts[1].matched, kDbr + "Box") << crate.concepts[1].route;
}

}  // namespace
}  // namespace rkg::executor::specify
