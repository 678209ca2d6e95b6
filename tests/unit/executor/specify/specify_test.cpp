// SPDX-License-Identifier: MIT
// Tests of task specification: KB and taxonomy files, symbolic look-up, canonicalization of an
// unseen concept, image descriptors, explanations and the executor hook.
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "executor/specify/cli.h"
#include "executor/specify/context_parser.h"
#include "executor/specify/hook.h"
#include "executor/specify/image_descriptor.h"
#include "executor/specify/specifier.h"
#include "storage/bulk_loader.h"

#ifdef RKG_SPECIFY_TEST_EXECUTOR
#include <type_traits>

#include "executor/executor.h"
static_assert(std::is_same_v<rkg::executor::SpecifyHook, rkg::executor::specify::TaskSpecifyHook>,
              "makeSpecifyHook plugs into Executor::setSpecifier");
#endif

namespace rkg::executor::specify {
namespace {

const std::string kKb = RKG_SPECIFY_KB_DIR;
const std::string kDbr = "http://dbpedia.org/resource/";
const std::string kKbNs = "https://w3id.org/rkg/kb#";

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One store with the knowledge base and the evaluation set, shared by the tests.
class SpecifyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("rkg_specify_test_" + std::to_string(::getpid())));
    std::filesystem::create_directories(*dir_);
    store_ = new storage::QuadStore((*dir_ / "kb.db").string());
    SpecifierConfig config;
    config.scenesDir = RKG_SPECIFY_SCENES_DIR;
    loadKnowledgeBase(*store_, kKb, config);
    auto txn = store_->write();
    storage::BulkLoader loader(txn);
    storage::LoadOptions o;
    o.syntax = storage::RdfSyntax::TriG;
    loader.loadString(readFile(kKb + "/evaluation.trig"), o);
    loader.finish();
    txn.commit();
    specifier_ = new Specifier(config);
  }
  static void TearDownTestSuite() {
    delete specifier_;
    delete store_;
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }

  Specification run(const std::string& context, Method method, cv::Mat image = {}) const {
    SpecifyRequest r;
    r.context = context;
    r.method = method;
    r.image = std::move(image);
    r.taskIri = "https://w3id.org/rkg/kgr#task_t";
    const auto snap = store_->read();
    return specifier_->specify(snap, r);
  }
  std::size_t count(const std::string& sparql) const {
    const auto snap = store_->read();
    const auto t = specifier_->select(snap, sparql);
    return t.rows.empty() || !t.rows[0][0] ? 0 : std::stoul(t.rows[0][0]->value);
  }

  static std::filesystem::path* dir_;
  static storage::QuadStore* store_;
  static Specifier* specifier_;
};

std::filesystem::path* SpecifyTest::dir_ = nullptr;
storage::QuadStore* SpecifyTest::store_ = nullptr;
Specifier* SpecifyTest::specifier_ = nullptr;

TEST(KnowledgeBaseFiles, EveryFileParses) {
  for (const char* f : {"experiences.trig", "evaluation.trig", "taxonomy.ttl"}) {
    const auto dir = std::filesystem::temp_directory_path() /
                     ("rkg_specify_parse_" + std::to_string(::getpid()) + "_" + f);
    std::filesystem::create_directories(dir);
    {
      storage::QuadStore store((dir / "s.db").string());
      auto txn = store.write();
      storage::BulkLoader loader(txn);
      storage::LoadOptions o;
      o.syntax =
          std::string(f).ends_with(".ttl") ? storage::RdfSyntax::Turtle : storage::RdfSyntax::TriG;
      const std::string text = readFile(kKb + "/" + f);
      ASSERT_FALSE(text.empty()) << f;
      EXPECT_NO_THROW(loader.loadString(text, o)) << f;
      EXPECT_GT(loader.finish().added, 50u) << f;
    }
    std::filesystem::remove_all(dir);
  }
}

TEST_F(SpecifyTest, KnowledgeBaseHas19ExperiencesAnd12EvaluationDemonstrations) {
  const std::string q =
      "SELECT (COUNT(DISTINCT ?g) AS ?n) WHERE { GRAPH ?g { ?t a <https://w3id.org/rkg/kgs#Task> "
      "; <https://w3id.org/rkg/kgs#hasTaskState> <https://w3id.org/rkg/kgs#Succeeded> } "
      "FILTER(STRSTARTS(STR(?g), \"https://w3id.org/rkg/graph/";
  EXPECT_EQ(count(q + "kb/\")) }"), 19u);
  EXPECT_EQ(count(q + "eval/\")) }"), 12u);
  // Lemon is absent from the experiences and present in the evaluation set.
  const std::string lemon =
      "SELECT (COUNT(*) AS ?n) WHERE { GRAPH ?g { ?o <http://www.w3.org/2002/07/owl#sameAs> <" +
      kDbr + "Lemon> } FILTER(STRSTARTS(STR(?g), \"https://w3id.org/rkg/graph/";
  EXPECT_EQ(count(lemon + "kb/\")) }"), 0u);
  EXPECT_GT(count(lemon + "eval/\")) }"), 0u);
}

TEST_F(SpecifyTest, EveryExperienceDecodesAsATaskGraphWithConstraintsAndAFrame) {
  const auto snap = store_->read();
  const auto t = specifier_->select(
      snap,
      "SELECT ?g ?scene WHERE { GRAPH ?g { ?t <https://w3id.org/rkg/kb#initialFrame> ?f . ?f "
      "<https://w3id.org/rkg/kb#sceneFile> ?scene } FILTER(STRSTARTS(STR(?g), "
      "\"https://w3id.org/rkg/graph/kb/\")) }");
  ASSERT_EQ(t.rows.size(), 19u);
  const task::TaskGraphCodec codec;
  for (const auto& r : t.rows) {
    const task::TaskDescription d = codec.fromRdf(specifier_->graphTriples(snap, r[0]->value));
    ASSERT_TRUE(d.tree.has_value()) << r[0]->value;
    EXPECT_FALSE(d.objects.empty());
    EXPECT_FALSE(d.objects.front().sameAs.empty());
    EXPECT_FALSE(d.combination.empty());
    EXPECT_FALSE(d.controlMode.empty());
    const std::string sig = constraintSignature(d.combination, *d.tree);
    EXPECT_NE(sig.find(':'), sig.size() - 1) << sig;
    EXPECT_TRUE(std::filesystem::exists(std::string(RKG_SPECIFY_SCENES_DIR) + "/" + r[1]->value));
  }
}

TEST(ContextParser, FindsActionAndMultiWordMentions) {
  const auto p = parseContext("Please move the marker pen into the box", {"marker pen", "box"});
  EXPECT_EQ(p.action, "Move");
  ASSERT_EQ(p.mentions.size(), 2u);
  EXPECT_EQ(p.mentions[0], "marker pen");
  EXPECT_EQ(p.mentions[1], "box");
  const auto q = parseContext("pick up the lemons", {});
  EXPECT_EQ(q.action, "Grasp");
  EXPECT_EQ(q.mentions, std::vector<std::string>{"lemons"});
}

TEST_F(SpecifyTest, SymbolicFindsTheMarkerPenExperience) {
  const Specification s = run("grasp the marker pen", Method::Symbolic);
  ASSERT_TRUE(s.found);
  EXPECT_EQ(s.path, "symbolic");
  EXPECT_TRUE(s.chosen.ends_with("exp_08") || s.chosen.ends_with("exp_09") ||
              s.chosen.ends_with("exp_10"))
      << s.chosen;
  EXPECT_EQ(s.signature, "Parallel:par,p2p");
  ASSERT_EQ(s.constraints.size(), 2u);
  EXPECT_EQ(s.constraints[0].type, "par");
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.constraints[0].targets, std::vector<std::string>{s.objects[0].iri});
}

TEST_F(SpecifyTest, SymbolicPrefersTheMatchingAction) {
  const Specification s = run("move the apple to the basket", Method::Symbolic);
  ASSERT_TRUE(s.found);
  EXPECT_TRUE(s.chosen.ends_with("exp_04") || s.chosen.ends_with("exp_05")) << s.chosen;
  EXPECT_EQ(s.signature, "Sequential:p2p,p2p");
  EXPECT_TRUE(s.ranking.front().actionMatched);
}

TEST_F(SpecifyTest, SymbolicAloneDoesNotKnowLemon) {
  const Specification s = run("grasp the lemon", Method::Symbolic);
  EXPECT_FALSE(s.found);
  EXPECT_EQ(s.path, "none");
}

TEST_F(SpecifyTest, CanonicalizationMapsLemonToAppleAndExplainsThePath) {
  const Specification s = run("grasp the lemon", Method::Canonical);
  ASSERT_TRUE(s.found);
  ASSERT_EQ(s.concepts.size(), 1u);
  const ConceptMatch& c = s.concepts[0];
  EXPECT_EQ(c.heard, kDbr + "Lemon");
  EXPECT_EQ(c.matched, kDbr + "Apple");
  EXPECT_EQ(c.via, "taxonomy");
  ASSERT_GE(c.path.size(), 2u);
  // A connected walk from Lemon to Apple through category links.
  std::string node = c.heard;
  bool viaCategory = false;
  for (const TaxonomyStep& st : c.path) {
    ASSERT_TRUE(st.subject == node || st.object == node) << node;
    node = st.subject == node ? st.object : st.subject;
    viaCategory |= node.find("Category:") != std::string::npos;
  }
  EXPECT_EQ(node, c.matched);
  EXPECT_TRUE(viaCategory);
  EXPECT_EQ(s.signature, "Sequential:p2p");
  // The tree is retargeted to the new lemon object.
  ASSERT_FALSE(s.constraints.empty());
  EXPECT_NE(s.constraints[0].points.find("lemon."), std::string::npos);
  const auto j = toJson(s);
  EXPECT_EQ(j["explanation"]["concepts"][0]["via"], "taxonomy");
  EXPECT_EQ(j["explanation"]["concepts"][0]["path"].size(), c.path.size());
}

TEST_F(SpecifyTest, SynonymsAndPluralsAreCanonical) {
  const Specification s = run("grasp the markers", Method::Canonical);
  ASSERT_TRUE(s.found);
  EXPECT_EQ(s.concepts[0].via, "altLabel");
  EXPECT_EQ(s.concepts[0].matched, kDbr + "Marker_pen");
  EXPECT_EQ(s.signature, "Parallel:par,p2p");
}

TEST_F(SpecifyTest, ImageDescriptorPrefersTheSameScene) {
  const cv::Mat a1 = specifier_->renderFrame("apple_basket.json", 1);
  const cv::Mat a2 = specifier_->renderFrame("apple_basket.json", 2);
  const cv::Mat pen = specifier_->renderFrame("pen_box.json", 3);
  const cv::Mat can = specifier_->renderFrame("drink_can.json", 4);
  ASSERT_FALSE(a1.empty());
  const ImageIndex index({a2, pen, can}, {"apple", "pen", "can"});
  const ImageDescriptor d1 = index.describe(a1);
  EXPECT_NEAR(similarity(d1, index.describe(a1)), 1.0, 1e-6);
  EXPECT_GT(similarity(d1, index.describe(a2)), similarity(d1, index.describe(pen)));
  EXPECT_GT(similarity(d1, index.describe(a2)), similarity(d1, index.describe(can)));
  EXPECT_EQ(index.rank(a1).front().first, "apple");
}

TEST_F(SpecifyTest, ImageMethodUsesTheMostSimilarStoredFrame) {
  const cv::Mat frame = specifier_->renderFrame("pen_box.json", 77);
  const Specification s = run("", Method::Image, frame);
  ASSERT_TRUE(s.found);
  EXPECT_EQ(s.path, "image");
  ASSERT_TRUE(s.ranking.front().imageSimilarity.has_value());
  EXPECT_EQ(s.signature, "Parallel:par,p2p");
}

TEST_F(SpecifyTest, CombinedFallsBackToTheImageForUnknownWords) {
  const cv::Mat frame = specifier_->renderFrame("pen_box.json", 78);
  const Specification s = run("grasp the gizmo", Method::Combined, frame);
  ASSERT_TRUE(s.found);
  EXPECT_EQ(s.path, "image");
  EXPECT_FALSE(s.notes.empty());
}

TEST_F(SpecifyTest, ExplanationTriplesAreWellFormed) {
  const Specification s = run("move the lemon to the bowl", Method::Canonical);
  ASSERT_TRUE(s.found);
  const std::string task = "https://w3id.org/rkg/kgr#task_t";
  const task::TripleSet t = specifier_->explanationTriples(s, task);
  ASSERT_GT(t.size(), 10u);
  std::set<std::string> predicates;
  for (const task::Triple& x : t.triples()) {
    EXPECT_TRUE(x.s.isIri()) << x.s.value;
    EXPECT_TRUE(x.p.isIri()) << x.p.value;
    EXPECT_FALSE(x.o.value.empty() && x.o.isIri());
    predicates.insert(x.p.value);
  }
  const auto spec = t.objects(storage::Term::iri(task), kKbNs + "specifiedBy");
  ASSERT_EQ(spec.size(), 1u);
  EXPECT_EQ(t.objects(*spec[0], kKbNs + "usedExperience").size(), 1u);
  EXPECT_EQ(t.objects(*spec[0], kKbNs + "hasConceptMatch").size(), 2u);
  for (const char* p : {"rdf-syntax-ns#subject", "rdf-syntax-ns#predicate", "rdf-syntax-ns#object"})
    EXPECT_EQ(predicates.count(std::string("http://www.w3.org/1999/02/22-") + p), 1u) << p;
  // Every reified taxonomy step is a triple that holds in the taxonomy graph.
  const auto snap = store_->read();
  for (const ConceptMatch& c : s.concepts)
    for (const TaxonomyStep& st : c.path) {
      const auto r = specifier_->select(
          snap, "SELECT ?x WHERE { GRAPH <" + specifier_->config().taxonomyGraph + "> { <" +
                    st.subject + "> <" + st.predicate + "> <" + st.object + "> BIND(1 AS ?x) } }");
      EXPECT_EQ(r.rows.size(), 1u) << st.subject << " " << st.object;
    }
  // bowl -> basket: the tie between containers is broken by the apple it co-occurs with.
  ASSERT_EQ(s.concepts.size(), 2u);
  EXPECT_EQ(s.concepts[1].matched, kDbr + "Basket");
  EXPECT_EQ(s.concepts[1].tieBreak, kDbr + "Apple");
}

TEST_F(SpecifyTest, HookFillsATaskGivenOnlyAContext) {
  auto shared = std::shared_ptr<const Specifier>(specifier_, [](const Specifier*) {});
  int explained = 0;
  HookOptions options;
  options.onSpecified = [&](const task::TaskDescription&, const Specification&,
                            const task::TripleSet& t) { explained += t.size() > 0 ? 1 : 0; };
  const TaskSpecifyHook hook = makeSpecifyHook(shared, options);
  task::TaskDescription d;
  d.iri = "https://w3id.org/rkg/kgr#task_9";
  d.contextLabel = "grasp the drink can";
  const auto snap = store_->read();
  hook(d, snap);
  ASSERT_TRUE(d.tree.has_value());
  EXPECT_EQ(constraintSignature(d.combination, *d.tree), "Sequential:p2l,p2p");
  ASSERT_EQ(d.objects.size(), 1u);
  EXPECT_EQ(explained, 1);
  // The codec can write the specified task (what the executor records).
  const task::TaskGraphCodec codec;
  EXPECT_NO_THROW(codec.toRdf(d));
}

TEST_F(SpecifyTest, ExplanationWriterPutsTheExplanationIntoTheTaskGraph) {
  auto shared = std::shared_ptr<const Specifier>(specifier_, [](const Specifier*) {});
  HookOptions options;
  options.onSpecified = explanationWriter(*store_);
  const TaskSpecifyHook hook = makeSpecifyHook(shared, options);
  task::TaskDescription d;
  d.iri = "https://w3id.org/rkg/kgr#task_42";
  d.contextLabel = "grasp the lemon";
  {
    const auto snap = store_->read();
    hook(d, snap);
  }
  ASSERT_TRUE(d.tree.has_value());
  const std::string q =
      "SELECT (COUNT(*) AS ?n) WHERE { GRAPH <https://w3id.org/rkg/graph/task/task_42> { <" +
      d.iri + "> <" + kKbNs + "specifiedBy> ?s . ?s <" + kKbNs + "hasConceptMatch> ?c . ?c <" +
      kKbNs + "matchedConcept> <" + kDbr + "Apple> } }";
  EXPECT_EQ(count(q), 1u);
}

TEST(SpecifyCli, PrintsConstraintsAndExplanation) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("rkg_specify_cli_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string db = (dir / "cli.db").string();
  std::vector<std::string> args{"specify", "--db",     db,          "--load-kb",
                                kKb,       "--method", "canonical", "grasp the lemon"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStdout();
  const int rc = specifyMain(static_cast<int>(argv.size()), argv.data());
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("p2p"), std::string::npos) << out;
  EXPECT_NE(out.find("Category:"), std::string::npos) << out;
  EXPECT_NE(out.find("taxonomy"), std::string::npos) << out;
  std::vector<std::string> bad{"specify", "--method", "telepathy", "x"};
  std::vector<char*> badv;
  for (std::string& a : bad) badv.push_back(a.data());
  EXPECT_EQ(specifyMain(static_cast<int>(badv.size()), badv.data()), 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace rkg::executor::specify

namespace rkg::executor::specify {
namespace {

/// `rkg specify ARGS... --db <fresh store>`: the exit code.
int specifyInFreshStore(std::vector<std::string> args) {
  const std::filesystem::path db = std::filesystem::temp_directory_path() /
                                   ("rkg_specify_cli_" + std::to_string(::getpid()) + ".db");
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(db.string() + ext);
  args.insert(args.begin(), {"specify", "--db", db.string()});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  const int code = specifyMain(static_cast<int>(argv.size()), argv.data());
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(db.string() + ext);
  return code;
}

TEST(SpecifyCli, UsesTheBundledKnowledgeBaseUnlessToldNotTo) {
  // Issue 18 point 5: a fresh store specifies from ontology/kb without --load-kb.
  EXPECT_EQ(specifyInFreshStore({"grasp the marker pen", "--method", "symbolic", "--json"}), 0);
  EXPECT_EQ(specifyInFreshStore({"grasp the marker pen", "--method", "symbolic", "--no-kb"}), 1);
  EXPECT_EQ(
      specifyInFreshStore({"grasp the marker pen", "--method", "symbolic", "--kb", kKb, "--json"}),
      0);
  EXPECT_EQ(specifyInFreshStore({"grasp the marker pen", "--kb", "/nonexistent/kb"}), 1);
  EXPECT_EQ(specifyInFreshStore({"grasp the marker pen", "--no-kb", "--load-kb", kKb}), 2);
}

}  // namespace
}  // namespace rkg::executor::specify
