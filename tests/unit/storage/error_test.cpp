// SPDX-License-Identifier: MIT
// The storage error hierarchy, and failures of background threads: counted and logged.
#include <dirent.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <thread>

#include "storage/error.h"
#include "storage/quad_store.h"
#include "storage/rdf_syntax.h"
#include "storage/writer_queue.h"
#include "test_util.h"

using namespace rkg::storage;
using rkg::storage::testing::TempDb;

namespace {

void commitOne(QuadStore& store, int n) {
  auto txn = store.write();
  txn.insert(Quad{txn.intern(Term::iri("http://example.org/s" + std::to_string(n))),
                  txn.intern(Term::iri("http://example.org/p")),
                  txn.intern(Term::literal(std::string(300, 'x'))), kDefaultGraph});
  txn.commit();
}

/// Lets the process open no more files: a connection opened later fails.
void noMoreFiles() {
  int highest = 2;
  if (DIR* d = opendir("/proc/self/fd")) {
    while (dirent* e = readdir(d)) highest = std::max(highest, std::atoi(e->d_name));
    closedir(d);
  }
  rlimit r{};
  getrlimit(RLIMIT_NOFILE, &r);
  r.rlim_cur = static_cast<rlim_t>(highest + 1);
  setrlimit(RLIMIT_NOFILE, &r);
  while (open("/dev/null", O_RDONLY) >= 0) {  // and the gaps below it are taken
  }
}

template <class F>
bool eventually(F done) {
  for (int i = 0; i < 300 && !done(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return done();
}

}  // namespace

TEST(StorageErrors, SyntaxErrorIsAStorageErrorWithItsPosition) {
  try {
    parseString("<http://a> <http://b> .\n", ParseOptions{RdfSyntax::Turtle, "", ""},
                [](const TermView&, const TermView&, const TermView&, const TermView&) {});
    FAIL() << "no error";
  } catch (const StorageError& e) {
    const auto* syntax = dynamic_cast<const SyntaxError*>(&e);
    ASSERT_NE(syntax, nullptr) << e.what();
    EXPECT_EQ(syntax->line, 1u);
  }
}

TEST(StorageErrors, WriterStoppedIsAStorageError) {
  TempDb db;
  QuadStore store(db.path());
  WriterQueue queue(store);
  queue.stop();
  auto f = queue.submit([](WriteTxn&) {});
  EXPECT_THROW(f.get(), StorageError);
  EXPECT_THROW(queue.run([](WriteTxn&) {}), WriterStopped);
}

TEST(StorageErrors, SqliteFailuresCarrySqlitesMessage) {
  TempDb db;
  QuadStore store(db.path());
  // A read-only store on a file that does not exist: the pool's own check.
  EXPECT_THROW(QuadStore(db.path() + ".none", StoreOptions{.readOnly = true}), StorageError);
  try {
    QuadStore(db.path() + "/no/such/dir.db");
    FAIL() << "no error";
  } catch (const StorageError& e) {
    EXPECT_NE(std::string(e.what()).find("unable to open database file"), std::string::npos)
        << e.what();
  }
}

// The checkpointer opens its connection at its first run: with no file descriptor left that
// fails, and the failure is counted and logged with the thread's name, not swallowed.
TEST(StorageErrorsDeathTest, AFailedCheckpointIsCountedAndLogged) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        int code = 1;
        {
          TempDb db;  // removed before the exit
          QuadStore store(db.path(), StoreOptions{.backgroundCheckpointBytes = 1024,
                                                  .checkpointRestartBytes = 1 << 30});
          noMoreFiles();  // the log and its index are open: commits need no new file
          commitOne(store, 1);
          const bool failed = eventually([&] { return store.checkpointStats().errors > 0; });
          commitOne(store, 2);  // commits still work
          code = failed && store.checkpointStats().runs == 0 ? 0 : 1;
        }
        std::exit(code);
      },
      ::testing::ExitedWithCode(0),
      "<3>rkg-checkpoint: checkpoint failed: cannot open .*\\(1 failure so far\\)");
}

TEST(StorageErrorsDeathTest, AFailedLogCopyIsCountedAndLogged) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        int code = 1;
        {
          TempDb db;
          // The checkpointer only reports the log's size here (its threshold is never reached);
          // past 1 KiB of log the gate closes and the copier opens its connection: it fails.
          QuadStore store(db.path(),
                          StoreOptions{.backgroundCheckpointBytes = std::uint64_t{1} << 40});
          commitOne(store, 0);
          noMoreFiles();
          WriterQueue queue(store, WriterQueue::Options{.logCapBytes = 1024});
          queue.run([](WriteTxn& txn) {
            txn.insert(Quad{txn.intern(Term::iri("http://example.org/a")),
                            txn.intern(Term::iri("http://example.org/p")),
                            txn.intern(Term::literal(std::string(3000, 'y'))), kDefaultGraph});
          });
          const bool failed = eventually([&] { return queue.gateStats().copyErrors > 0; });
          queue.run([](WriteTxn&) {});  // writes still work
          code = failed ? 0 : 1;
        }
        std::exit(code);
      },
      ::testing::ExitedWithCode(0), "<3>rkg-logcopy: log copy failed: cannot open .*");
}
