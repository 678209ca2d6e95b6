// SPDX-License-Identifier: MIT
// Fast loading of whole RDF documents inside one write transaction.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "storage/quad_store.h"
#include "storage/rdf_syntax.h"

namespace rkg::storage {

struct LoadOptions {
  /// Syntax of the input; unset: from the file extension.
  std::optional<RdfSyntax> syntax;
  /// When set, every statement goes into this graph instead of the one the document names.
  std::optional<Term> graph;
  /// Base IRI (default: the file's file:// IRI).
  std::string baseIri;
  /// Called about every 100k statements with the running count.
  std::function<void(std::uint64_t)> progress;
};

struct LoadResult {
  std::uint64_t statements = 0;  ///< statements parsed
  std::uint64_t added = 0;       ///< quads that were not in the store before
};

/// Loads documents into the store through the caller's write transaction: terms are encoded
/// with an in-memory cache, quads are buffered and inserted in each index's sort order. The
/// caller commits (all of it) or rolls back (nothing of it).
class BulkLoader {
 public:
  explicit BulkLoader(WriteTxn& txn);
  ~BulkLoader();
  /// Parses one document ("-" is standard input). Throws SyntaxError on bad input.
  void load(const std::string& path, const LoadOptions& options);
  /// Parses a document held in memory.
  void loadString(std::string_view text, const LoadOptions& options);
  /// Writes what is buffered and refreshes statistics; returns the totals.
  LoadResult finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rkg::storage
