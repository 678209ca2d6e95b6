// SPDX-License-Identifier: MIT
// The offline concept taxonomy: labels and synonyms to DBpedia concepts, and the shortest
// dct:subject / skos:broader path from an unseen concept to the nearest known one.
#pragma once

#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace rkg::executor::specify {

/// One taxonomy link on a canonicalization path, as the triple that holds in the taxonomy
/// (so it may be traversed against its direction).
struct TaxonomyStep {
  std::string subject, predicate, object;
  bool operator==(const TaxonomyStep&) const = default;
};

/// How one mention of the context was mapped to a concept of the knowledge base.
struct ConceptMatch {
  std::string mention;  ///< the words of the context
  std::string heard;    ///< the concept the mention denotes (may be unknown to the KB)
  std::string matched;  ///< the knowledge-base concept it is matched to (empty: none)
  /// "label" | "altLabel" (synonym or plural) | "wordnet" (nearest known by hypernyms) |
  /// "taxonomy" (nearest known in the DBpedia slice) | "none"
  std::string via;
  std::vector<TaxonomyStep> path;  ///< from `heard` to `matched` (via == "taxonomy")
  /// The path as labels, e.g. "tangerine > mandarin > citrus > edible fruit < apple (Apple)"
  /// (WordNet: ">" climbs to a hypernym, "<" descends to a hyponym).
  std::string route;
  /// The co-occurring concept that broke a tie between equally near candidates, if any.
  std::string tieBreak;
};

/// Concepts, categories and their links. Built from triples; knows nothing of the store.
class Taxonomy {
 public:
  /// rdfs:label (preferred) or skos:altLabel (synonym, plural) of a concept.
  void addLabel(std::string matched, std::string_view label, bool preferred);
  /// A dct:subject or skos:broader link.
  void addLink(std::string subject, std::string predicate, std::string object);

  /// Every label and synonym (for the context parser's phrases).
  std::vector<std::string> phrases() const;
  /// The concept named by `mention` (lower case), and whether through a preferred label.
  /// Empty when no label matches.
  std::pair<std::string, bool> lookUp(std::string_view mention) const;

  /// Maps `mention` onto one of `known` (concepts used by experiences). `cooccurring`: known
  /// concepts that appear in experiences together with each known concept, and `resolved` the
  /// concepts already chosen for the other mentions; among equally near candidates the one
  /// whose path climbs fewest links (the most specific common category) wins, then the one
  /// co-occurring with a resolved concept, then the one in most experiences, then the
  /// smallest IRI.
  ConceptMatch canonicalize(std::string_view mention, const std::set<std::string>& known,
                            const std::map<std::string, std::set<std::string>>& cooccurring,
                            const std::map<std::string, int>& experienceCount,
                            const std::vector<std::string>& resolved) const;

  std::size_t linkCount() const { return links_.size(); }

 private:
  std::map<std::string, std::pair<std::string, bool>> labels_;  // label -> concept, preferred
  std::vector<TaxonomyStep> links_;
  std::multimap<std::string, std::size_t> byNode_;  // node -> links touching it
};

}  // namespace rkg::executor::specify
