// SPDX-License-Identifier: MIT
// Online backup: the copy is one snapshot of a store being written, and opens as a store.
#include "storage/backup.h"

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

#include "test_util.h"

using namespace rkg::storage;
using rkg::storage::testing::allQuads;
using rkg::storage::testing::TempDb;

namespace {

Term ex(const std::string& local) { return Term::iri("http://example.org/" + local); }

constexpr int kPerTxn = 10;

/// Transaction k adds <s{k}> <p> <o{j}> for j < kPerTxn in graph <g{k % 3}>.
void writeTxn(QuadStore& store, int k) {
  WriteTxn w = store.write();
  TermId s = w.intern(ex("s" + std::to_string(k))), p = w.intern(ex("p"));
  TermId g = w.intern(ex("g" + std::to_string(k % 3)));
  for (int j = 0; j < kPerTxn; ++j) w.insert({s, p, w.intern(ex("o" + std::to_string(j))), g});
  w.commit();
}

}  // namespace

TEST(Backup, UnderConcurrentWritesIsExactlyOneVersion) {
  TempDb db, out;
  QuadStore store(db.path());
  writeTxn(store, 0);
  const std::uint64_t v0 = *store.read().dataVersion();  // the version after transaction 0
  std::atomic<bool> stop{false};
  std::atomic<int> written{1};
  std::thread writer([&] {
    for (int k = 1; !stop; ++k) {
      writeTxn(store, k);
      written = k + 1;
    }
  });
  while (written < 50) std::this_thread::yield();
  BackupResult r = backup(store, out.path());
  const int atBackup = written;
  while (written < atBackup + 50) std::this_thread::yield();  // writes went on after it
  stop = true;
  writer.join();

  EXPECT_FALSE(std::filesystem::exists(out.path() + "-wal"));
  EXPECT_GT(r.bytes, 0u);
  EXPECT_GE(r.dataVersion, v0 + 49);
  const int txns = static_cast<int>(r.dataVersion - v0) + 1;  // transactions 0 .. txns-1
  QuadStore copy(out.path());
  ReadTxn t = copy.read();
  EXPECT_EQ(t.dataVersion(), std::optional<std::uint64_t>(r.dataVersion));
  EXPECT_EQ(t.integrityCheck(), "ok");
  EXPECT_EQ(t.count(QuadPattern{}), static_cast<std::uint64_t>(txns * kPerTxn));
  EXPECT_TRUE(t.lookup(ex("s" + std::to_string(txns - 1))));
  auto later = t.lookup(ex("s" + std::to_string(txns)));
  if (later) {  // its term may not exist; if it does, none of its quads is there
    QuadPattern pat;
    pat.s = *later;
    EXPECT_EQ(t.count(pat), 0u);
  }
  // Every transaction is there whole.
  for (int k = 0; k < txns; ++k) {
    QuadPattern pat;
    pat.s = t.lookup(ex("s" + std::to_string(k))).value_or(0);
    ASSERT_EQ(t.count(pat), static_cast<std::uint64_t>(kPerTxn)) << k;
  }
  EXPECT_EQ(t.namedGraphs().size(), 3u);
  // The source as of now holds more, and the copy is a store that takes writes.
  EXPECT_GT(store.read().count(QuadPattern{}), t.count(QuadPattern{}));
  WriteTxn w = copy.write();
  w.insert({w.intern(ex("x")), w.intern(ex("p")), w.intern(ex("y")), kDefaultGraph});
  w.commit();
}

TEST(Backup, RefusesToOverwriteUnlessAsked) {
  TempDb db, out;
  QuadStore store(db.path());
  writeTxn(store, 0);
  { std::ofstream(out.path()) << "not a store"; }
  EXPECT_THROW(backup(store, out.path()), StorageError);
  {
    std::ifstream in(out.path());
    std::string s;
    std::getline(in, s);
    EXPECT_EQ(s, "not a store");  // untouched
  }
  BackupResult r = backup(store, out.path(), BackupOptions{true});
  QuadStore copy(out.path());
  std::string why;
  EXPECT_TRUE(isomorphic(allQuads(copy.read()), allQuads(store.read()), &why)) << why;
  EXPECT_EQ(r.dataVersion, *store.read().dataVersion());
  EXPECT_THROW(backup(store, db.path(), BackupOptions{true}), StorageError);  // itself
  EXPECT_THROW(backup(store, "/nonexistent-dir/x.db"), StorageError);
}
