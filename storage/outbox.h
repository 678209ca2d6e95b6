// SPDX-License-Identifier: MIT
// The replication outbox (issue 16): every committed change to the quads, written as rows of
// the store's own table `rkg_outbox` by a commit observer, in the same SQLite transaction as
// the change, so that nothing acknowledged is missing from it after a crash. A shipper
// (server/upstream/) reads the rows in commit order, sends them upstream and removes them.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "storage/commit_observer.h"
#include "storage/quad_store.h"

namespace rkg::storage {

/// What a row of the outbox asks the upstream to do.
enum class OutboxOp : std::uint8_t {
  Insert = 1,  ///< the quad was added
  Delete = 2,  ///< the quad was removed
  Clear = 3,   ///< every quad of the graph was removed (CLEAR, DROP, GSP PUT/DELETE)
  /// The outbox was full when the graph changed: the upstream's copy of the graph is to be
  /// replaced by the graph as a snapshot taken when the row is shipped. One such row a graph
  /// at most is pending (not yet started by the shipper), so the outbox stays bounded.
  Resync = 4,
};

/// One row, in commit order (`seq` grows, never reused).
struct OutboxRow {
  std::int64_t seq = 0;
  std::int64_t atMicros = 0;  ///< system clock of the commit, microseconds since 1970
  OutboxOp op = OutboxOp::Insert;
  Quad quad;  ///< Clear and Resync use only quad.g
};

/// The outbox's size, counted from the table (exact) or kept in memory (Outbox::approx).
struct OutboxCounts {
  bool exists = false;            ///< the table is in the store
  std::uint64_t rows = 0;         ///< rows pending
  std::uint64_t quads = 0;        ///< Insert and Delete rows among them
  std::uint64_t graphOps = 0;     ///< Clear rows
  std::uint64_t resyncs = 0;      ///< Resync rows
  std::int64_t firstSeq = 0;      ///< 0 when empty
  std::int64_t lastSeq = 0;       ///< 0 when empty
  std::int64_t oldestMicros = 0;  ///< commit time of the first row (0 when empty)
  /// Estimated bytes the rows take in the file (kRowBytes a row).
  std::uint64_t bytes() const { return rows * kRowBytes; }
  /// SQLite's size of one row with its B-tree share (7 integers, measured: ~36 bytes of
  /// record and cell at 1 KiB pages, rounded up).
  static constexpr std::uint64_t kRowBytes = 48;
};

/// The observer writing the outbox. Register it with QuadStore::addCommitObserver; the
/// shipper's side (fetch, acknowledge, counts) works on any snapshot of the store.
class Outbox : public CommitObserver {
 public:
  struct Options {
    /// The cap: once the rows would take more than this (estimated), a change is recorded as
    /// one Resync row per graph touched instead of a row per quad, until the shipper has
    /// brought the outbox under half the cap again.
    std::uint64_t maxBytes = std::uint64_t{256} << 20;
  };
  explicit Outbox(Options options) : options_(options) {}
  static constexpr const char* kTable = "rkg_outbox";

  void onAttach(CommitContext& txn) override;
  void onCommit(CommitContext& txn, const Delta& delta) override;

  /// Up to `limit` rows after `afterSeq`, in order. `txn` sees the committed outbox.
  static std::vector<OutboxRow> fetch(const Snapshot& txn, std::int64_t afterSeq,
                                      std::size_t limit);
  /// Exact counts from the table (a scan of it; `exists` false when there is no outbox).
  static OutboxCounts count(const Snapshot& txn);
  /// Removes the rows up to `seq` inclusive (after the upstream answered 2xx for them). Run
  /// it in a write transaction (e.g. a WriterQueue write). Returns the rows removed.
  static std::uint64_t acknowledge(WriteTxn& txn, std::int64_t seq);

  /// The shipper tells where it is: rows up to `seq` are started (a Resync row at `seq` is
  /// being shipped): a later change to its graph while the outbox is full needs a new row.
  void setShipperPosition(std::int64_t seq) { position_.store(seq); }
  /// The shipper tells what it removed (keeps the in-memory counts near the table's).
  void acknowledged(std::uint64_t rows, std::uint64_t quads);
  /// The shipper's exact count replaces the in-memory one.
  void recount(const OutboxCounts& exact);
  /// Counts kept in memory (exact after recount, then updated by every commit and ack).
  OutboxCounts approx() const;
  /// Whether changes are being recorded as Resync rows (the outbox reached its cap).
  bool overflowed() const { return overflowed_.load(); }
  const Options& options() const { return options_; }
  /// Rows written since start-up, and Resync rows among them.
  std::uint64_t rowsWritten() const { return written_.load(); }
  std::uint64_t resyncsWritten() const { return resyncsWritten_.load(); }
  /// Incremented by every commit that wrote rows (the shipper waits on it).
  std::uint64_t commits() const { return commits_.load(); }

 private:
  void resync(CommitContext& txn, TermId g, std::int64_t at);
  Options options_;
  std::atomic<std::int64_t> position_{0};
  std::atomic<std::uint64_t> rows_{0}, quads_{0}, written_{0}, resyncsWritten_{0}, commits_{0};
  std::atomic<bool> overflowed_{false};
};

}  // namespace rkg::storage
