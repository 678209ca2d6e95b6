// SPDX-License-Identifier: MIT
// Loading the schema (ontology/sem.ttl, kgs.ttl, prefixes.ttl) into its own named graph at
// start-up, idempotently: unchanged files write nothing, changed files replace the graph.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "executor/task/vocabulary.h"
#include "storage/quad_store.h"

namespace rkg::executor {

/// A schema file is missing, unreadable or not valid Turtle; the message names the file (and
/// line:column). Nothing was written.
class OntologyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OntologyOptions {
  /// The folder holding the files (the source tree's `ontology/`, or the installed
  /// `<prefix>/share/rkg/ontology`).
  std::string directory = "ontology";
  /// Loaded in this order; all of them must exist.
  std::vector<std::string> files = {"sem.ttl", "kgs.ttl", "prefixes.ttl"};
  /// The files are written with the documented default kgs/kgr/revt namespaces; IRIs (and
  /// xsd:anyURI namespace literals) under them are rewritten to these.
  task::Namespaces namespaces;
};

/// What loadOntology() did.
struct OntologyLoad {
  std::string graph;          ///< the schema graph's IRI
  std::string digest;         ///< of the files' bytes and the namespaces, kept in the graph
  bool written = false;       ///< false: the graph already held exactly these files
  std::uint64_t triples = 0;  ///< triples in the graph (the digest triple included)
};

/// The schema graph's IRI: `<graphs>ontology` (https://w3id.org/rkg/graph/ontology).
std::string ontologyGraph(const task::Namespaces& namespaces);

/// Makes the schema graph hold exactly the files' triples plus
/// `<graph> kgs:sourceDigest "<digest>"`. When the stored digest equals the files' digest,
/// only a read transaction is used; otherwise the graph is cleared and refilled in one write
/// transaction, so readers see the old schema or the new one, never a mix. Throws
/// OntologyError (before writing) for a missing or invalid file, storage::StorageError.
OntologyLoad loadOntology(storage::QuadStore& store, const OntologyOptions& options = {});

}  // namespace rkg::executor
