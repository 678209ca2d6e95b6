// SPDX-License-Identifier: MIT
// The write path's log: gathered WAL writes, background checkpoints, commits that survive a kill.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "storage/quad_store.h"
#include "test_util.h"

using namespace rkg::storage;
using rkg::storage::testing::TempDb;

namespace {

/// Commits `quads` quads with fresh subjects (and a long literal each, so pages fill fast).
void commitBatch(QuadStore& store, int batch, int quads) {
  auto txn = store.write();
  TermId p = txn.intern(Term::iri("http://example.org/p"));
  TermId g = txn.intern(Term::iri("http://example.org/g"));
  for (int i = 0; i < quads; ++i) {
    std::string n = std::to_string(batch) + "_" + std::to_string(i);
    txn.insert(Quad{txn.intern(Term::iri("http://example.org/s" + n)), p,
                    txn.intern(Term::literal(n + std::string(200, 'x'))), g});
  }
  txn.commit();
}

std::uint64_t countQuads(const QuadStore& store) { return store.read().count(QuadPattern{}); }

}  // namespace

TEST(WalLog, EveryCommitIsVisibleToAnotherConnectionAtOnce) {
  TempDb db;
  QuadStore store(db.path());
  // Small, medium (> one 124 KiB write) and large (> the 4 MiB gathering limit) transactions.
  const int sizes[] = {1, 12, 700, 20000, 3};
  std::uint64_t expected = 0;
  int batch = 0;
  for (int size : sizes) {
    commitBatch(store, batch++, size);
    expected += static_cast<std::uint64_t>(size);
    EXPECT_EQ(countQuads(store), expected) << "after a commit of " << size << " quads";
    // A second store object is another set of connections (another process sees the same).
    QuadStore other(db.path(), StoreOptions{.readOnly = true});
    EXPECT_EQ(countQuads(other), expected);
  }
  EXPECT_EQ(store.read().integrityCheck(), "ok");
}

TEST(WalLog, RolledBackTransactionsLeaveNoTrace) {
  TempDb db;
  {
    QuadStore store(db.path());
    commitBatch(store, 0, 50);
    {
      auto txn = store.write();
      TermId x = txn.intern(Term::iri("http://example.org/x"));
      for (int i = 0; i < 2000; ++i)
        txn.insert(Quad{x, x, txn.intern(Term::literal(std::to_string(i))), kDefaultGraph});
      txn.rollback();
    }
    commitBatch(store, 1, 50);
    EXPECT_EQ(countQuads(store), 100u);
  }
  QuadStore reopened(db.path());
  EXPECT_EQ(countQuads(reopened), 100u);
  EXPECT_EQ(reopened.read().integrityCheck(), "ok");
}

TEST(WalLog, ANewFileTakesThePageSizeAFileThatExistsKeepsItsOwn) {
  TempDb db;
  {
    StoreOptions o;
    o.pageSize = 4096;
    QuadStore store(db.path(), o);
    commitBatch(store, 0, 12);
    EXPECT_EQ(store.checkpointStats().pageSize, 4096u);
  }
  {
    QuadStore reopened(db.path());  // the default (1 KiB) does not apply to it
    EXPECT_EQ(reopened.checkpointStats().pageSize, 4096u);
    EXPECT_EQ(countQuads(reopened), 12u);
    commitBatch(reopened, 1, 12);
    // Thresholds are bytes: the log's size is its pages times the file's page size.
    const CheckpointStats st = reopened.checkpointStats();
    EXPECT_GT(st.lastLogPages, 0u);
    EXPECT_EQ(st.lastLogBytes(), st.lastLogPages * 4096u);
  }
  TempDb fresh;
  QuadStore store(fresh.path());
  commitBatch(store, 0, 12);
  EXPECT_EQ(store.checkpointStats().pageSize, 1024u);
  EXPECT_EQ(store.read().integrityCheck(), "ok");
}

TEST(WalLog, BackgroundCheckpointsLetTheLogRestart) {
  TempDb db;
  StoreOptions o;
  o.backgroundCheckpointBytes = 32 << 10;
  o.checkpointRestartBytes = 32 << 10;
  QuadStore store(db.path(), o);
  for (int b = 0; b < 400; ++b) commitBatch(store, b, 12);
  // Wait until the checkpointer has run and is idle (no run for a while).
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::uint64_t runs = 0;
  for (int quiet = 0; quiet < 20 && std::chrono::steady_clock::now() < deadline;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::uint64_t now = store.checkpointStats().runs;
    quiet = now == runs && now > 0 ? quiet + 1 : 0;
    runs = now;
  }
  CheckpointStats st = store.checkpointStats();
  EXPECT_GT(st.runs, 0u);
  EXPECT_GT(st.pagesCopied, 0u);
  EXPECT_GT(st.restarts, 0u);
  EXPECT_EQ(st.inlineRuns, 0u);
  // (The log's size after the last commit depends on when the last restart came: 1,600-3,000
  // pages here, 27 under TSan when it came just before the last commit; not asserted.)
  // The last run copied the log to its end: the next commit starts it over.
  commitBatch(store, 400, 12);
  EXPECT_LT(store.checkpointStats().lastLogPages, 100u);
  EXPECT_EQ(countQuads(store), 4812u);
  EXPECT_EQ(store.read().integrityCheck(), "ok");
}

TEST(WalLog, BelowTheRestartThresholdRunsNeverHoldTheWriter) {
  TempDb db;
  StoreOptions o;
  o.backgroundCheckpointBytes = 32 << 10;
  o.checkpointRestartBytes = std::uint64_t{1} << 40;
  QuadStore store(db.path(), o);
  for (int b = 0; b < 200; ++b) commitBatch(store, b, 12);
  auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (store.checkpointStats().runs == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_GT(store.checkpointStats().runs, 0u);
  EXPECT_EQ(store.checkpointStats().restarts, 0u);
  EXPECT_EQ(countQuads(store), 2400u);
}

TEST(WalLog, NoCheckpointBelowTheThresholdAndTheLogSizeIsReported) {
  TempDb db;
  StoreOptions o;
  o.backgroundCheckpointBytes = std::uint64_t{1} << 40;  // the background never triggers
  o.checkpointHardLimitBytes = std::uint64_t{1} << 40;
  QuadStore quiet(db.path(), o);
  for (int b = 0; b < 20; ++b) commitBatch(quiet, b, 12);
  EXPECT_EQ(quiet.checkpointStats().runs, 0u);
  EXPECT_EQ(quiet.checkpointStats().inlineRuns, 0u);
  EXPECT_GT(quiet.checkpointStats().lastLogPages, 0u);
}

TEST(WalLog, WritesAtTheLogsEndCoverWholeBlocks) {
  // A write that ends inside a block the page cache lacks makes the kernel read the block
  // inside the commit; the shim pads writes at the log's end to the block's end instead, so
  // the log file always ends on a block boundary (SQLite's frames alone are 4,120 bytes).
  TempDb db;
  StoreOptions o;
  o.backgroundCheckpointBytes = std::uint64_t{1} << 40;  // the log only grows
  o.checkpointHardLimitBytes = std::uint64_t{1} << 40;
  std::uint64_t expected = 0;
  {
    QuadStore store(db.path(), o);
    int batch = 0;
    for (int size : {1, 2, 12, 700, 3, 20000, 1}) {
      commitBatch(store, batch++, size);
      expected += static_cast<std::uint64_t>(size);
      const auto bytes = std::filesystem::file_size(db.path() + "-wal");
      EXPECT_EQ(bytes % 4096, 0u) << "after a commit of " << size << " quads: " << bytes;
      EXPECT_EQ(countQuads(store), expected);
    }
  }
  // The zeros past the last frame end the log for recovery like any invalid frame.
  QuadStore reopened(db.path(), o);
  EXPECT_EQ(countQuads(reopened), expected);
  EXPECT_EQ(reopened.read().integrityCheck(), "ok");
}

TEST(WalLog, AcknowledgedCommitsSurviveSigkill) {
  TempDb db;
  { QuadStore create(db.path()); }
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(fds[0]);
    QuadStore store(db.path());
    for (int b = 0;; ++b) {
      commitBatch(store, b, 12);
      // Acknowledge after the commit returned, as the server does.
      if (write(fds[1], &b, sizeof b) != sizeof b) _exit(1);
    }
  }
  close(fds[1]);
  int acked = -1, b = 0;
  auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(800);
  while (std::chrono::steady_clock::now() < until && read(fds[0], &b, sizeof b) == sizeof b)
    acked = b;
  kill(child, SIGKILL);
  while (read(fds[0], &b, sizeof b) == sizeof b) acked = b;  // acknowledged before the kill
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_GE(acked, 10) << "the child committed too little to test anything";
  QuadStore store(db.path());
  EXPECT_EQ(store.read().integrityCheck(), "ok");
  // Every acknowledged batch is there, whole; at most the one in flight came on top.
  std::uint64_t n = countQuads(store);
  EXPECT_GE(n, static_cast<std::uint64_t>(acked + 1) * 12);
  EXPECT_LE(n, static_cast<std::uint64_t>(acked + 2) * 12);
  EXPECT_EQ(n % 12, 0u);
}
