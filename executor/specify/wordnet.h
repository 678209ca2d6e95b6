// SPDX-License-Identifier: MIT
// WordNet 3.0 nouns as RDF (SKOS) in their own named graph, and the climb from any noun a
// person may say to the concepts the knowledge base has experiences for.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "executor/specify/taxonomy.h"
#include "query/results/table.h"
#include "storage/quad_store.h"

namespace rkg::executor::specify {

/// Synset IRIs are `<kWordNetNamespace>n<8-digit offset>` (the offset in WordNet 3.0 data.noun).
inline constexpr std::string_view kWordNetNamespace = "https://w3id.org/rkg/wordnet/3.0/";
inline constexpr std::string_view kSkosNamespace = "http://www.w3.org/2004/02/skos/core#";

/// Where the WordNet database files are (Debian `wordnet-base`).
std::string defaultWordNetDir();

/// What a conversion read and wrote.
struct WordNetStats {
  std::size_t synsets = 0;     ///< noun synsets (skos:Concept)
  std::size_t lemmas = 0;      ///< skos:prefLabel + skos:altLabel
  std::size_t hypernyms = 0;   ///< skos:broader (hypernym and instance hypernym pointers)
  std::size_t hyponyms = 0;    ///< skos:narrower (hyponym and instance hyponym pointers)
  std::size_t polysemous = 0;  ///< lemmas with more than one noun sense (index.noun)
  std::size_t quads = 0;       ///< statements loaded
  double parseMs = 0;          ///< reading data.noun and writing N-Triples
  double loadMs = 0;           ///< the bulk load and commit
};

/// Converts WordNet's data.noun (the database file, read directly) to N-Triples: per synset
/// `a skos:Concept`, `skos:prefLabel` (its first lemma) and `skos:altLabel` (the others),
/// `skos:definition` (the gloss), `skos:broader` / `skos:narrower` for hypernym / hyponym
/// pointers (instance ones included), all literals `@en`, lemmas with spaces for underscores.
/// Throws std::runtime_error when the file cannot be read or a line is malformed.
std::string convertWordNetNouns(const std::string& dataNounPath, WordNetStats* stats = nullptr);

/// Converts index.noun's sense order of each lemma with more than one noun sense to
/// N-Triples: `<kWordNetNamespace>w/<lemma> a rdf:Seq ; rdfs:label "lemma"@en ; rdf:_1 <most
/// frequent sense> ; rdf:_2 ...` (a lemma with one sense has none: its sense is its synset).
std::string convertWordNetSenses(const std::string& indexNounPath, WordNetStats* stats = nullptr);

/// Loads the converted nouns of `dir` into `graph` in one write transaction (the graph is
/// replaced). Also writes `<graph> dct:source "WordNet 3.0 data.noun"`.
WordNetStats loadWordNet(storage::QuadStore& store, const std::string& dir,
                         const std::string& graph);

/// loadWordNet unless `graph` is already in the store (then nothing is read; 0 quads). A store
/// without the database files (`dir` missing) is left alone: returns quads = 0.
WordNetStats ensureWordNet(storage::QuadStore& store, const std::string& dir,
                           const std::string& graph);

/// The noun forms WordNet's morphy would try for `word` (lower case): the word itself, then
/// the detachment rules for nouns (-s, -ses, -xes, -zes, -ches, -shes, -men, -ies).
std::vector<std::string> nounForms(std::string_view word);

/// Climbs WordNet's hypernyms from the senses of a mention to the nearest synset mapped to a
/// knowledge-base concept. Every look-up is a SPARQL SELECT through `select`.
class WordNetClimber {
 public:
  using Select = std::function<query::results::ResultTable(const std::string& sparql)>;
  /// `graph`: the WordNet graph. `mapped`: synset IRI -> knowledge-base concept (only the
  /// concepts experiences use).
  WordNetClimber(Select select, std::string graph, std::map<std::string, std::string> mapped);

  /// Whether `phrase` (lower case) is a WordNet noun (directly or by morphy).
  bool isNoun(std::string_view phrase) const;

  /// Maps `mention` to a knowledge-base concept: the synsets of its longest suffix that is a
  /// noun (all senses), each climbed by hypernyms to a common ancestor with a mapped synset;
  /// the least cost wins: links up + links down + the sense's rank - 1. `via` is "wordnet",
  /// `heard` the sense used, `path` the skos:broader triples from `heard` up and down to the
  /// mapped synset, `route` the same as labels ("tangerine > mandarin > ... < apple").
  /// `via` is "none" when no sense reaches a mapped synset within `maxDepth` links up, or when
  /// the best one is less similar than `minSimilarity` (Wu-Palmer: 2 depth(common) /
  /// (depth(heard) + depth(mapped)), depths counted from `entity` as 1): "flamingo" and
  /// "apple" meet only at "whole, unit" and are no match.
  /// `allowed`: when set, only mapped synsets of these concepts are targets (the grasped
  /// object of a context climbs only to concepts some experience grasped).
  ConceptMatch climb(std::string_view mention, const std::set<std::string>* allowed = nullptr,
                     int maxDepth = 20) const;
  /// The Wu-Palmer similarity threshold of climb() (default 0.5).
  void setMinSimilarity(double s) { minSimilarity_ = s; }

 private:
  /// synset -> links up from the start, and the hypernym it was reached from.
  struct Reach {
    int depth = 0;
    std::string from;
  };
  std::map<std::string, Reach> ancestors(const std::vector<std::string>& start, int maxDepth) const;
  /// The synsets with one of `forms` as a lemma, each with its sense rank for that lemma.
  std::vector<std::pair<std::string, int>> synsetsOf(const std::vector<std::string>& forms) const;
  std::string label(const std::string& synset) const;

  Select select_;
  double minSimilarity_ = 0.5;
  std::string graph_;
  std::map<std::string, std::string> mapped_;
  std::map<std::string, std::map<std::string, Reach>> mappedAncestors_;  // per mapped synset
  mutable std::map<std::string, bool> nounCache_;
  mutable std::map<std::string, std::string> labelCache_;
};

}  // namespace rkg::executor::specify
