// SPDX-License-Identifier: MIT
// The outbox's rows as SPARQL 1.1 Update text: INSERT DATA / DELETE DATA / CLEAR operations in
// commit order, each graph mapped to its upstream name, blank nodes skolemized.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "storage/outbox.h"
#include "storage/term.h"

namespace rkg::server::upstream {

/// How local terms become upstream terms.
struct TermMapping {
  /// Prepended to every graph IRI (empty: graphs keep their names). The default graph is
  /// `prefix + "default"` with a prefix and the upstream's default graph without.
  std::string graphPrefix;
  /// Blank nodes become IRIs `skolemBase + hex(dictionary id)`: SPARQL Update refuses blank
  /// nodes in DELETE DATA and makes fresh ones at every INSERT DATA, so a replayed batch would
  /// duplicate them. Empty: graphPrefix + ".well-known/genid/", or rkg's own base without one.
  std::string skolemBase;
  std::string base() const;
};

/// Appends the upstream form of a term (`id` is its dictionary id, for blank nodes).
void appendTerm(std::string& out, const storage::Term& t, storage::TermId id,
                const TermMapping& map);
/// The upstream graph IRI of a local graph (in <>), or empty for the upstream default graph.
std::string graphName(const storage::Term& g, bool isDefault, const TermMapping& map);

/// Builds one request from consecutive rows: runs of Insert or Delete rows become one
/// INSERT DATA / DELETE DATA operation each (quads grouped by graph), Clear rows CLEAR SILENT,
/// joined with " ;" in the rows' order (the order matters between runs, not inside one: an
/// operation's quads are a set). Resync rows are not handled here.
class UpdateText {
 public:
  using Decode = std::function<storage::Term(storage::TermId)>;
  UpdateText(const TermMapping& map, Decode decode) : map_(map), decode_(std::move(decode)) {}
  /// Adds a row (not a Resync row).
  void add(const storage::OutboxRow& row);
  /// Adds a quad to an INSERT DATA run (for a graph's resync).
  void addInsert(const storage::Quad& q);
  /// Starts the text with an operation of its own (e.g. "DROP SILENT GRAPH <g>").
  void addOperation(const std::string& op);
  /// The text so far (closing an open run), and its size estimate while building.
  std::string finish();
  std::size_t bytes() const { return ops_.size() + run_.size(); }
  std::size_t quads() const { return quads_; }
  bool empty() const { return ops_.empty() && run_.empty(); }

 private:
  void openRun(storage::OutboxOp op, storage::TermId g);
  void closeRun();
  void closeGraph();
  const std::string& term(storage::TermId id);
  const TermMapping& map_;
  Decode decode_;
  std::string ops_;  // finished operations
  std::string run_;  // the open INSERT/DELETE DATA operation
  storage::OutboxOp runOp_ = storage::OutboxOp::Clear;
  bool graphOpen_ = false;
  bool braces_ = false;  // the open graph has a GRAPH <g> { block
  storage::TermId graph_ = 0;
  std::size_t quads_ = 0;
  // Terms already written in this request (an event's subject recurs in its quads).
  std::vector<std::pair<storage::TermId, std::string>> cache_;
};

}  // namespace rkg::server::upstream
