// SPDX-License-Identifier: MIT
// Task specification from the knowledge base (paper Algorithm 1, first stage): symbolic,
// canonicalizing, image-based and combined look-up of past experiences, with explanations.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>

#include "executor/bt/spec.h"
#include "executor/specify/context_parser.h"
#include "executor/specify/image_descriptor.h"
#include "executor/specify/taxonomy.h"
#include "executor/specify/wordnet.h"
#include "executor/task/task_graph.h"
#include "executor/task/triples.h"
#include "query/engine.h"
#include "storage/quad_store.h"

namespace rkg::executor::specify {

/// How a specification is looked up.
enum class Method {
  Symbolic,   ///< object labels of the context matched literally against the experiences
  Canonical,  ///< symbolic over DBpedia concepts, unseen concepts mapped through the taxonomy
  Image,      ///< the most similar stored initial camera frame
  Combined,   ///< canonical first; the image breaks ties between constraint sets, or falls back
};

/// "symbolic", "canonical", "image", "combined".
std::string_view methodName(Method method);
/// The method of a name, or nullopt.
std::optional<Method> parseMethod(std::string_view name);

/// Where the knowledge base lives in the store, and where scene files are.
struct SpecifierConfig {
  task::Namespaces namespaces;
  /// Named graphs whose IRI starts with this are experiences (default `<graphs>kb/`).
  std::string knowledgePrefix;
  /// The taxonomy graph (default `<graphs>taxonomy`).
  std::string taxonomyGraph;
  /// The WordNet graph (default `<graphs>wordnet`); used by canonicalization when present.
  std::string wordnetGraph;
  /// Directory of the simulator's scene files, for rendering the stored initial frames.
  std::string scenesDir;
  /// The `kb:` namespace of the frame and explanation terms.
  std::string kbNamespace = "https://w3id.org/rkg/kb#";
};

/// One geometric constraint of a specified tree, in tree (pre-)order.
struct Constraint {
  std::string type;                  ///< p2p | p2l | l2l | par
  std::string node;                  ///< node name in the tree
  std::vector<std::string> targets;  ///< object IRIs of the new task
  std::string points;                ///< the `points` parameter, if any
};

/// An experience that matched, with why.
struct ExperienceMatch {
  std::string task;     ///< experience task IRI
  std::string graph;    ///< its named graph
  std::string context;  ///< its context label
  double score = 0;
  bool actionMatched = false;
  std::vector<std::string> matchedConcepts;  ///< labels (symbolic) or DBpedia IRIs
  std::optional<double> imageSimilarity;
  std::string signature;  ///< the constraint set, see constraintSignature()
};

/// What a specification says and how it was reached.
struct Specification {
  bool found = false;
  Method method = Method::Symbolic;  ///< what was asked for
  std::string path;                  ///< what decided: "symbolic", "canonical", "image", "none"
  std::string context;
  std::string taskIri;  ///< the new task (names its objects)
  ParsedContext parsed;
  std::vector<ConceptMatch> concepts;    ///< one per mention (canonical and combined)
  std::vector<ExperienceMatch> ranking;  ///< best first (at most a few)
  std::string chosen;                    ///< the experience the constraints come from
  std::vector<std::string> notes;        ///< tie-breaks, fallbacks
  std::string combination;               ///< kgs:SequentialCombination | ParallelCombination
  std::string controlMode;
  std::vector<Constraint> constraints;
  std::string signature;
  std::vector<task::TaskObject> objects;  ///< of the new task, one per mention
  std::optional<bt::NodeSpec> tree;       ///< the experience's tree, retargeted
};

/// "Sequential:p2p,p2l" style: combination local name and constraint types in tree order.
std::string constraintSignature(std::string_view combinationIri, const bt::NodeSpec& tree);

/// A request: the context, optionally the first camera frame.
struct SpecifyRequest {
  std::string context;
  cv::Mat image;  ///< BGR; empty when there is none
  Method method = Method::Combined;
  /// IRI of the new task (names its objects); default kgr:specified.
  std::string taskIri;
};

/// Looks experiences up in the store through the SPARQL engine. Thread-safe.
class Specifier {
 public:
  explicit Specifier(SpecifierConfig config = {});
  ~Specifier();

  /// Specifies the constraints and tree of `request` from the experiences in `snapshot`.
  Specification specify(const storage::Snapshot& snapshot, const SpecifyRequest& request) const;

  /// Runs a SELECT query and returns its table (used by the tests and the benchmark).
  query::results::ResultTable select(const storage::Snapshot& snapshot,
                                     std::string_view sparql) const;
  /// The triples of one named graph, through a CONSTRUCT query.
  task::TripleSet graphTriples(const storage::Snapshot& snapshot, std::string_view graph) const;
  /// Renders the initial frame of a scene file (relative to scenesDir) with a jitter seed.
  cv::Mat renderFrame(const std::string& sceneFile, unsigned seed) const;

  /// The image index over the experiences' initial frames (built once per experience set).
  const ImageIndex& imageIndex(const storage::Snapshot& snapshot) const;

  /// Explanation of `spec` as RDF about `taskIri` (for the task graph).
  task::TripleSet explanationTriples(const Specification& spec, std::string_view taskIri) const;

  const SpecifierConfig& config() const { return config_; }

 private:
  struct Candidate;
  std::vector<ExperienceMatch> lookUp(const storage::Snapshot& snapshot,
                                      const ParsedContext& parsed,
                                      const std::vector<ConceptMatch>* concepts,
                                      const std::vector<std::string>& labels) const;
  void finish(const storage::Snapshot& snapshot, Specification& spec) const;

  SpecifierConfig config_;
  query::QueryEngine engine_;
  task::Vocabulary vocab_;
  task::TaskGraphCodec codec_;
  mutable std::mutex imageMutex_;
  mutable std::string imageKey_;
  mutable std::unique_ptr<ImageIndex> images_;
};

/// The explanation and the result as JSON (REST response, `rkg specify`).
nlohmann::json toJson(const Specification& spec);

/// Loads ontology/kb into `store`: `experiences.trig` as is, `taxonomy.ttl` and `wordnet.ttl`
/// (the concepts' synsets) into the taxonomy graph of `config`. Returns the number of quads
/// loaded. WordNet itself is loaded by ensureWordNet (wordnet.h).
std::size_t loadKnowledgeBase(storage::QuadStore& store, const std::string& kbDir,
                              const SpecifierConfig& config = {});

}  // namespace rkg::executor::specify
