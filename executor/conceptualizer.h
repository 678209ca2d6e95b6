// SPDX-License-Identifier: MIT
// Conceptualization (paper §III-B): each tick's trace becomes tick-instance events, written
// as one batch per tick through an EventWriter into the task's history graph.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "executor/bt/trace.h"
#include "executor/latency_histogram.h"
#include "storage/quad_store.h"
#include "storage/term.h"
#include "storage/writer_queue.h"

namespace rkg::executor {

/// Terms that every tick of one task reuses (predicates, classes, statuses, node IRIs, actor,
/// place, the history graph at index 0). Writers may cache their ids per table.
struct SharedTerms {
  std::vector<storage::Term> terms;
};

/// One tick's events: the unit of visibility (a reader sees whole ticks or nothing of them).
struct EventBatch {
  /// A term reference: below kLocal an index into `shared->terms`, else into `local`.
  using Ref = std::uint32_t;
  static constexpr Ref kLocal = 0x80000000u;

  std::shared_ptr<const SharedTerms> shared;  ///< terms()[0] is the graph
  std::vector<storage::Term> local;           ///< this tick's own terms (instances, literals)
  std::vector<std::array<Ref, 3>> triples;
  std::uint64_t tick = 0;
  /// When the tick ended (for tick-to-commit latency).
  std::chrono::steady_clock::time_point created{};

  Ref addLocal(storage::Term t) {
    local.push_back(std::move(t));
    return kLocal | static_cast<Ref>(local.size() - 1);
  }
  const storage::Term& term(Ref r) const {
    return (r & kLocal) ? local[r & ~kLocal] : shared->terms[r];
  }
};

/// Where tick events go. The default, StoreEventWriter, writes through the store's one
/// writer queue (storage::WriterQueue), which group-commits them with every other write.
class EventWriter {
 public:
  virtual ~EventWriter() = default;
  /// Hands over one tick. It must become visible atomically, in submission order. May return
  /// before it is committed; a failure is reported by a later submit() or flush().
  virtual void submit(EventBatch batch) = 0;
  /// Blocks until every submitted batch is committed; throws the first write failure.
  virtual void flush() = 0;
};

/// Counts of what a writer committed, and tick-to-commit latencies.
struct WriterStats {
  std::uint64_t batches = 0;
  /// Transactions that carried at least one batch (shared with other writes, if any).
  std::uint64_t commits = 0;
  std::uint64_t quads = 0;
  /// Microseconds from EventBatch::created to the commit that made it visible, per batch.
  /// (Histograms: a long-running server keeps a fixed size, quantiles within 3%.)
  LatencyHistogram latency;
  /// Wall-clock microseconds of each commit (write transaction opened to committed).
  LatencyHistogram commit;
  /// Of which waiting to open the write transaction (another writer, a checkpoint's tail).
  LatencyHistogram open;
  /// CPU time the committing thread spent, split by phase (seconds): opening the
  /// transaction, encoding terms (dictionary), inserting quads, and COMMIT (the WAL write).
  /// Begin and COMMIT count whole transactions, other writes in them included.
  double cpuBegin = 0, cpuEncode = 0, cpuInsert = 0, cpuCommit = 0;
  /// The q-quantile (0..1) of latency, commit and open, in microseconds (0 when empty).
  double latencyQuantile(double q) const { return latency.quantile(q); }
  double commitQuantile(double q) const { return commit.quantile(q); }
  double openQuantile(double q) const { return open.quantile(q); }
};

/// Writes each batch as one write of a storage::WriterQueue: the batch is all-or-nothing and
/// batches commit in submission order, sharing transactions with whatever else the queue
/// carries (rkgd's updates and Graph Store writes). `GroupCommit` (default): submit() queues
/// the batch and returns, so a quiet writer commits every tick and a busy one groups the
/// ticks that waited. `PerTick`: submit() returns once its batch is committed (on the caller's
/// thread when the queue is idle). When the store cannot keep up, submit() blocks once
/// `maxPendingQuads` wait (memory stays bounded; ticking slows down).
class StoreEventWriter final : public EventWriter {
 public:
  enum class Mode { PerTick, GroupCommit };
  static constexpr std::size_t kDefaultMaxPendingQuads = 2'000'000;
  /// Writes through `queue`, the one every other write to its store goes through.
  explicit StoreEventWriter(storage::WriterQueue& queue, Mode mode = Mode::GroupCommit,
                            std::size_t maxPendingQuads = kDefaultMaxPendingQuads);
  /// Writes through a queue of its own over `store` (tests and tools where nothing else
  /// writes, or where other writers use QuadStore::write()).
  explicit StoreEventWriter(storage::QuadStore& store, Mode mode = Mode::GroupCommit,
                            std::size_t maxPendingQuads = kDefaultMaxPendingQuads);
  ~StoreEventWriter() override;
  StoreEventWriter(const StoreEventWriter&) = delete;
  StoreEventWriter& operator=(const StoreEventWriter&) = delete;

  void submit(EventBatch batch) override;
  void flush() override;
  WriterStats stats() const;
  storage::WriterQueue& queue() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// What the conceptualizer needs to know about the task and its tree, indexed by bt::NodeId.
struct ConceptualizerSetup {
  std::string historyGraph;
  std::string actor;                     ///< empty: no sem:hasActor
  std::string place;                     ///< empty: no sem:hasPlace
  std::vector<std::string> nodeIris;     ///< the abstract node event of each node
  std::vector<std::string> nodeClasses;  ///< kgs:SequenceNodeEvent, ... of each node
  std::string kgs = "https://w3id.org/rkg/kgs#";
  std::string revt = "https://w3id.org/rkg/revt#";
};

/// The IRI of node `nodeIri`'s tick instance at root tick `tick`: "<nodeIri>_t<tick>".
std::string tickInstanceIri(const std::string& nodeIri, std::uint64_t tick);
/// The IRI of the event "node `nodeIri` was halted during root tick `tick`" (for a
/// cancellation: before tick `tick`, which never ran): "<nodeIri>_h<tick>".
std::string haltInstanceIri(const std::string& nodeIri, std::uint64_t tick);
/// xsd:dateTime lexical form in UTC with milliseconds, e.g. "2026-12-14T02:00:03.250Z"
/// (the storage layer inlines it, so timestamps are range-filterable).
std::string dateTimeLexical(std::int64_t epochMillis);

/// Turns traces into event batches. For every record of a tick, with I = the tick instance:
///   I a <node class> ; kgs:hasStatus revt:Success|Running|Failure ; kgs:tickIndex n ;
///     sem:hasTimeStamp t ; sem:hasActor a ; sem:hasPlace p .   <node> sem:hasSubEvent I .
///   I kgs:nextEvent J          for J = trace.routedNext(I)   (sequence; failed fallback child)
///   P kgs:hasConcurrentEvent I for P = trace.concurrentParent(I)   (parallel)
/// and for every running node halted during the tick (or by a cancellation), H = its halt
/// event, typed, timed and linked like a tick instance:
///   H a <node class> ; kgs:hasStatus revt:Halted ; kgs:tickIndex n ; ... <node> sem:hasSubEvent H
///   . H kgs:haltedBy B           for B = the tick instance whose tick halted it (none on cancel)
class Conceptualizer {
 public:
  Conceptualizer(ConceptualizerSetup setup, EventWriter& writer);
  /// Conceptualizes one tick, or a cancellation (trace.isCancellation(): only halts);
  /// `epochMillis` is the wall time of the tick's start. A trace with nothing in it (a
  /// cancellation of a tree that was not running) writes nothing.
  void conceptualize(const bt::TickTrace& trace, std::int64_t epochMillis);

  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t events() const { return events_; }
  std::uint64_t quads() const { return quads_; }

 private:
  enum SharedIndex : EventBatch::Ref {
    kGraph,
    kType,
    kHasStatus,
    kNextEvent,
    kConcurrent,
    kTickIndex,
    kTimeStamp,
    kActorP,
    kPlaceP,
    kSubEvent,
    kSuccess,
    kRunning,
    kFailure,
    kHalted,
    kHaltedBy,
    kActor,
    kPlace,
    kFirstNode
  };
  std::shared_ptr<SharedTerms> shared_;
  ConceptualizerSetup setup_;
  EventWriter& writer_;
  std::vector<EventBatch::Ref> instances_;  // per record of the current tick
  std::uint64_t ticks_ = 0, events_ = 0, quads_ = 0;
};

}  // namespace rkg::executor
