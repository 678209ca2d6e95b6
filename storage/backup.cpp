// SPDX-License-Identifier: MIT
// backup(): SQLite's online backup API over one read snapshot of the store.
#include "storage/backup.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "storage/detail/sqlite.h"

namespace rkg::storage {

namespace {

void syncFile(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw StorageError("backup: cannot open " + path + " to sync it");
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  if (!ok) throw StorageError("backup: cannot sync " + path);
}

}  // namespace

BackupResult backup(const QuadStore& store, const std::string& outFile, BackupOptions options) {
  namespace fs = std::filesystem;
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  if (!options.overwrite && fs::exists(outFile, ec))
    throw StorageError("backup: " + outFile + " exists (not overwritten)");
  if (fs::weakly_canonical(outFile, ec) == fs::weakly_canonical(store.path(), ec))
    throw StorageError("backup: " + outFile + " is the store itself");
  const std::string tmp = outFile + ".tmp-" + std::to_string(::getpid());
  auto removeTmp = [&] {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(tmp + suffix, ec);
  };
  removeTmp();
  BackupResult result;
  try {
    // A connection of its own, outside the pool: its read transaction is the backup's snapshot.
    detail::Db src(store.path(), true);
    src.exec("BEGIN");
    {
      detail::Stmt v(src.get(), "SELECT value FROM meta WHERE key='data_version'");
      if (v.step()) result.dataVersion = static_cast<std::uint64_t>(v.int64(0));
    }
    {
      detail::Db dst(tmp, false);
      dst.exec("PRAGMA journal_mode=OFF");
      dst.exec("PRAGMA synchronous=OFF");
      sqlite3_backup* b = sqlite3_backup_init(dst.get(), "main", src.get(), "main");
      if (!b) throw detail::failure(dst.get(), sqlite3_errcode(dst.get()), "backup");
      // All pages in one step: the source's read transaction (begun above) is held throughout,
      // so commits by others neither restart nor change the copy.
      int rc = sqlite3_backup_step(b, -1);
      int rcFinish = sqlite3_backup_finish(b);
      if (rc != SQLITE_DONE) throw detail::failure(dst.get(), rc, "backup");
      detail::check(dst.get(), rcFinish, "backup");
      // The copy's header says WAL like its source; as a lone file it is a rollback-journal
      // file that QuadStore switches to WAL when it opens it.
      dst.exec("PRAGMA journal_mode=DELETE");
    }
    src.exec("COMMIT");
    syncFile(tmp);
    fs::rename(tmp, outFile);
    removeTmp();
    const std::string dir = fs::path(outFile).parent_path().string();
    syncFile(dir.empty() ? "." : dir);
  } catch (const fs::filesystem_error& e) {
    removeTmp();
    throw StorageError(std::string("backup: ") + e.what());
  } catch (...) {
    removeTmp();
    throw;
  }
  result.bytes = static_cast<std::uint64_t>(fs::file_size(outFile, ec));
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace rkg::storage
