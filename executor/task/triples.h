// SPDX-License-Identifier: MIT
// A small in-memory set of RDF triples with subject look-ups: how task graphs are read and
// built before they are stored, so that an invalid graph never reaches the store.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "storage/quad_store.h"
#include "storage/term.h"

namespace rkg::executor::task {

/// One triple of owning terms.
struct Triple {
  storage::Term s, p, o;
  bool operator==(const Triple&) const = default;
  auto operator<=>(const Triple&) const = default;
};

/// Triples in insertion order, indexed by subject.
class TripleSet {
 public:
  void add(storage::Term s, storage::Term p, storage::Term o);
  void add(const Triple& t) { add(t.s, t.p, t.o); }
  /// Shorthands: IRI subject and predicate; object an IRI or a literal.
  void addIri(std::string_view s, std::string_view p, std::string_view o);
  void addLiteral(std::string_view s, std::string_view p, std::string_view lexical,
                  std::string_view datatype = {});

  const std::vector<Triple>& triples() const { return triples_; }
  std::size_t size() const { return triples_.size(); }
  /// Objects of (s, p, ?o) in insertion order.
  std::vector<const storage::Term*> objects(const storage::Term& s, std::string_view p) const;
  /// The single object of (s, p, ?o), nullptr if none; throws TaskGraphError naming `s` if
  /// there are several.
  const storage::Term* object(const storage::Term& s, std::string_view p) const;
  /// Subjects of (?s, p, o).
  std::vector<const storage::Term*> subjects(std::string_view p, const storage::Term& o) const;
  /// Every triple with subject s.
  std::vector<const Triple*> about(const storage::Term& s) const;

  /// Reads a whole named graph from the store.
  static TripleSet fromGraph(const storage::Snapshot& snapshot, storage::TermId graph);
  /// Sorted copy of the triples (for comparisons in tests).
  std::vector<Triple> sorted() const;

 private:
  std::vector<Triple> triples_;
  std::multimap<storage::Term, std::size_t, std::less<>> bySubject_;
};

}  // namespace rkg::executor::task
