// SPDX-License-Identifier: MIT
// The SPARQL query engine: parse -> algebra -> optimize -> plan -> evaluate -> results sink.
// This is what the HTTP server and the CLI call.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "query/opt/optimizer.h"
#include "query/results/writer.h"
#include "storage/quad_store.h"

namespace rkg::query {

namespace eval {
class ServiceClient;  // query/eval/service.h
}

/// Options of one query execution.
struct QueryOptions {
  /// Base IRI for relative IRIs in the query text.
  std::string baseIri;
  /// Without FROM (and protocol graphs), the default graph is the union of all graphs
  /// instead of the store's own default graph.
  bool unionDefaultGraph = false;
  /// SPARQL Protocol default-graph-uri / named-graph-uri: when either is given, they replace
  /// the query's FROM / FROM NAMED.
  std::vector<std::string> defaultGraphUris;
  std::vector<std::string> namedGraphUris;
  /// The query fails with DeadlineExceeded past this point (query/error.h).
  std::optional<std::chrono::steady_clock::time_point> deadline;
  /// The deepest query the parser accepts (parse::Options::maxDepth); deeper ones fail with
  /// LimitExceeded "max-query-depth".
  unsigned maxDepth = 400;
  /// Set to true by another thread to stop the query (QueryCancelled).
  const std::atomic<bool>* cancel = nullptr;
  /// At most this many solutions (or triples) are sent; 0 means no limit.
  std::uint64_t rowLimit = 0;
  /// Optimizer passes to run.
  opt::Options optimizer;
  /// Store statistics for join ordering; when null the engine uses its own cached copy
  /// (refreshed after 5 minutes, or at once after invalidateStatistics()).
  const storage::StoreStats* statistics = nullptr;
  /// How SERVICE reaches other endpoints (query/eval/service.h); null: SERVICE fails.
  const eval::ServiceClient* services = nullptr;
};

/// Receives a query's answer: begin/row*/end for SELECT, boolean for ASK, beginGraph/
/// triple*/endGraph for CONSTRUCT and DESCRIBE. Views are valid only during the call.
class ResultSink {
 public:
  virtual ~ResultSink() = default;
  virtual void begin(std::span<const std::string> variables) = 0;
  virtual void row(std::span<const std::optional<storage::TermView>> values) = 0;
  virtual void end() = 0;
  virtual void boolean(bool value) = 0;
  virtual void beginGraph() {}
  virtual void triple(const storage::TermView& s, const storage::TermView& p,
                      const storage::TermView& o) = 0;
  virtual void endGraph() {}
};

/// A sink that sends SELECT/ASK answers to a results writer and triples to a callback.
class WriterSink final : public ResultSink {
 public:
  using TripleFn = std::function<void(const storage::TermView&, const storage::TermView&,
                                      const storage::TermView&)>;
  explicit WriterSink(results::ResultsWriter& writer, TripleFn triples = {})
      : writer_(writer), triples_(std::move(triples)) {}
  void begin(std::span<const std::string> variables) override { writer_.begin(variables); }
  void row(std::span<const std::optional<storage::TermView>> values) override {
    writer_.row(values);
  }
  void end() override { writer_.end(); }
  void boolean(bool value) override { writer_.boolean(value); }
  void triple(const storage::TermView& s, const storage::TermView& p,
              const storage::TermView& o) override {
    if (triples_) triples_(s, p, o);
  }

 private:
  results::ResultsWriter& writer_;
  TripleFn triples_;
};

/// A sink that keeps everything in memory (tests, the conformance runner).
class CollectingSink final : public ResultSink {
 public:
  void begin(std::span<const std::string> variables) override { table_.begin(variables); }
  void row(std::span<const std::optional<storage::TermView>> values) override {
    table_.row(values);
  }
  void end() override { table_.end(); }
  void boolean(bool value) override { table_.boolean(value); }
  void beginGraph() override { isGraph_ = true; }
  void triple(const storage::TermView& s, const storage::TermView& p,
              const storage::TermView& o) override {
    triples_.push_back(
        {storage::Term::fromView(s), storage::Term::fromView(p), storage::Term::fromView(o)});
  }
  const results::QueryResult& result() const { return table_.result(); }
  /// CONSTRUCT / DESCRIBE output (subject, predicate, object).
  const std::vector<std::array<storage::Term, 3>>& triples() const { return triples_; }
  bool isGraph() const { return isGraph_; }

 private:
  results::TableBuilder table_;
  std::vector<std::array<storage::Term, 3>> triples_;
  bool isGraph_ = false;
};

/// The query form that was executed.
enum class QueryForm { Select, Construct, Ask, Describe };

/// What one execution did and how long each stage took.
struct QueryStats {
  QueryForm form = QueryForm::Select;
  std::uint64_t rows = 0;  ///< solutions or triples sent
  bool truncated = false;  ///< rowLimit cut the answer short
  double parseMicros = 0, optimizeMicros = 0, planMicros = 0, evalMicros = 0;
  std::vector<opt::PassTiming> passes;
};

/// Runs SPARQL 1.1 queries against snapshots of a store. Thread-safe: one engine serves
/// every request; each call uses only its snapshot.
class QueryEngine {
 public:
  QueryEngine();
  ~QueryEngine();

  /// Parses, optimizes, plans and evaluates `sparql` on `snapshot`, streaming the answer to
  /// `sink`. Throws the QueryError classes of query/error.h (ParseError for a bad query,
  /// LimitExceeded, EvaluationError, DeadlineExceeded, QueryCancelled) and
  /// storage::StorageError.
  QueryStats execute(const storage::Snapshot& snapshot, std::string_view sparql,
                     const QueryOptions& options, ResultSink& sink) const;

  /// The algebra, the optimized algebra and the physical plan of `sparql`, as text.
  std::string explain(const storage::Snapshot& snapshot, std::string_view sparql,
                      const QueryOptions& options) const;

  /// Forgets the cached store statistics (call after large writes; they also expire).
  void invalidateStatistics() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rkg::query
