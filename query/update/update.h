// SPDX-License-Identifier: MIT
// SPARQL 1.1 Update execution: the parser's Update AST applied to one write transaction.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "query/error.h"
#include "query/parse/ast.h"
#include "storage/quad_store.h"

namespace rkg::query::update {

namespace ast = query::ast;

/// The RDF dataset a WHERE clause is matched against; an unset list means the store's own
/// (its default graph, resp. all of its named graphs).
struct UpdateDataset {
  std::optional<std::vector<std::string>> defaultGraphs;  ///< IRIs merged into the default graph
  std::optional<std::vector<std::string>> namedGraphs;
};

/// A solution of a WHERE clause: variable name (without '?') to its term.
using Solution = std::unordered_map<std::string, storage::Term>;

/// Matches a WHERE clause inside the update's transaction (the query engine implements it).
class PatternEvaluator {
 public:
  virtual ~PatternEvaluator() = default;
  /// Calls `onSolution` for every solution of `where` over `dataset`, reading through `txn`.
  virtual void evaluate(const storage::Snapshot& txn, const ast::GroupGraphPattern& where,
                        const UpdateDataset& dataset,
                        const std::function<void(const Solution&)>& onSolution) = 0;
};

struct UpdateOptions {
  /// LOAD <file:...> may read files below this folder only; empty: LOAD of files refused.
  std::string loadDir;
  /// The protocol's using-graph-uri / using-named-graph-uri (an error if the request also has
  /// USING or WITH).
  std::vector<std::string> usingGraphs;
  std::vector<std::string> usingNamedGraphs;
  /// Prepended to blank-node labels so that each request's blank nodes are fresh.
  std::string blankPrefix;
  /// For DELETE/INSERT ... WHERE and DELETE WHERE; nullptr: those throw query::NotImplemented.
  PatternEvaluator* evaluator = nullptr;
};

struct UpdateResult {
  std::uint64_t inserted = 0;  ///< quads that were new
  std::uint64_t deleted = 0;   ///< quads that were present
  std::uint64_t operations = 0;
};

/// Runs every operation of `update` in order inside `txn`. The caller commits; on an exception
/// it must roll back, so a request is all or nothing. Throws UpdateError, storage::SyntaxError
/// (LOAD of a bad document) or storage::StorageError.
UpdateResult execute(storage::WriteTxn& txn, const ast::Update& update,
                     const UpdateOptions& options);

/// The path LOAD may read for `iri` (a file: IRI under `loadDir`), or an UpdateError Forbidden.
std::string loadPath(const std::string& iri, const std::string& loadDir);

}  // namespace rkg::query::update
