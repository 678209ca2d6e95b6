// SPDX-License-Identifier: MIT
// The WAL write-gathering VFS shim (see wal_vfs.h).
#include "storage/detail/wal_vfs.h"

#include "storage/detail/sqlite.h"

#include <sqlite3.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <new>
#include <string>

namespace rkg::storage::detail {
namespace {

constexpr int kWalHeaderBytes = 32;
constexpr int kFrameHeaderBytes = 24;
/// Beyond this the buffer is written out even before the commit frame (big transactions).
constexpr std::size_t kMaxBuffer = 4u << 20;
/// The largest write handed to the underlying VFS at once.
constexpr std::size_t kMaxWrite = 124u << 10;
/// The file system's block: writes at the log's end are padded to a multiple of it.
constexpr sqlite3_int64 kBlock = 4096;

sqlite3_vfs* root = nullptr;
sqlite3_vfs shim;
sqlite3_io_methods walMethods;

std::uint32_t bigEndian32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

/// A WAL file: our methods first, then the pending bytes, then the real file.
struct WalFile {
  sqlite3_file base;
  sqlite3_file* real;
  std::string buffer;  ///< bytes for [start, start + buffer.size())
  sqlite3_int64 start = 0;
  sqlite3_int64 flushAt = -1;   ///< write out once the buffer reaches this offset
  std::uint32_t pageSize = 0;   ///< from the log header; 0 while unknown
  sqlite3_int64 highWater = 0;  ///< end of what this handle wrote since the last log header
  bool passThrough = false;     ///< unknown layout: no gathering at all

  const sqlite3_io_methods* m() const { return real->pMethods; }

  int flush() {
    int rc = SQLITE_OK;
    if (buffer.empty()) return rc;
    // A write that ends inside a file-system block the page cache lacks makes the kernel read
    // the block first, inside the commit, queued behind the checkpoints' writes (tens of ms).
    // At the log's end the rest of that block holds nothing anyone reads (frames of an older
    // cycle, or nothing), so the write is padded with zeros to the block's end; the next
    // frame overwrites them, and recovery stops at them as at any invalid frame. A write then
    // starts where the previous one ended (in the page cache) and ends on a block boundary.
    const sqlite3_int64 end = start + static_cast<sqlite3_int64>(buffer.size());
    if (end >= highWater) {
      highWater = end;
      buffer.resize(buffer.size() + static_cast<std::size_t>((kBlock - end % kBlock) % kBlock));
    }
    // The unix VFS writes at most 128 KiB - 1 per call (it masks the length with 0x1ffff).
    for (std::size_t at = 0, n; at < buffer.size() && rc == SQLITE_OK; at += n) {
      // Pieces end on block boundaries of the file, so that no piece ends inside a block.
      const auto pos = start + static_cast<sqlite3_int64>(at);
      n = std::min(kMaxWrite - static_cast<std::size_t>(pos % kBlock), buffer.size() - at);
      rc = m()->xWrite(real, buffer.data() + at, static_cast<int>(n), pos);
    }
    buffer.clear();
    flushAt = -1;
    return rc;
  }

  /// The page size of the log, read from its header when this handle did not write it.
  bool knowPageSize() {
    if (pageSize) return true;
    unsigned char h[kWalHeaderBytes];
    if (m()->xRead(real, h, kWalHeaderBytes, 0) != SQLITE_OK) return false;
    pageSize = bigEndian32(h + 8);
    return pageSize >= 512 && pageSize <= 65536;
  }

  int write(const void* data, int amount, sqlite3_int64 offset) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    if (offset == 0 && amount >= kWalHeaderBytes) {
      pageSize = bigEndian32(bytes + 8);
      highWater = 0;
    }
    if (passThrough || (offset != 0 && !knowPageSize())) {
      passThrough = true;
      int rc = flush();
      return rc != SQLITE_OK ? rc : m()->xWrite(real, data, amount, offset);
    }
    // A frame whose header carries a non-zero database size is a commit frame: the commit is
    // complete once its page is in.
    sqlite3_int64 frameBytes = kFrameHeaderBytes + static_cast<sqlite3_int64>(pageSize);
    if (offset >= kWalHeaderBytes && (offset - kWalHeaderBytes) % frameBytes == 0 &&
        amount >= kFrameHeaderBytes && bigEndian32(bytes + 4) != 0)
      flushAt = offset + frameBytes;
    sqlite3_int64 end = start + static_cast<sqlite3_int64>(buffer.size());
    if (!buffer.empty() && (offset < start || offset > end)) {
      sqlite3_int64 keep = flushAt;
      int rc = flush();
      if (rc != SQLITE_OK) return rc;
      flushAt = keep;
    }
    if (buffer.empty()) start = offset;
    std::size_t at = static_cast<std::size_t>(offset - start);
    std::size_t n = static_cast<std::size_t>(amount);
    if (at == buffer.size()) {  // the usual case: the next frame
      buffer.append(static_cast<const char*>(data), n);
    } else {  // a page rewritten within the transaction
      if (at + n > buffer.size()) buffer.resize(at + n);
      std::memcpy(buffer.data() + at, data, n);
    }
    if ((flushAt >= 0 && start + static_cast<sqlite3_int64>(buffer.size()) >= flushAt) ||
        buffer.size() >= kMaxBuffer)
      return flush();
    return SQLITE_OK;
  }
};

WalFile* wal(sqlite3_file* f) { return reinterpret_cast<WalFile*>(f); }

int walClose(sqlite3_file* f) {
  WalFile* w = wal(f);
  int rc = w->flush();
  int rc2 = w->m()->xClose(w->real);
  w->~WalFile();
  return rc != SQLITE_OK ? rc : rc2;
}
int walRead(sqlite3_file* f, void* p, int n, sqlite3_int64 off) {
  WalFile* w = wal(f);
  if (int rc = w->flush(); rc != SQLITE_OK) return rc;
  return w->m()->xRead(w->real, p, n, off);
}
int walWrite(sqlite3_file* f, const void* p, int n, sqlite3_int64 off) {
  return wal(f)->write(p, n, off);
}
int walTruncate(sqlite3_file* f, sqlite3_int64 size) {
  WalFile* w = wal(f);
  if (int rc = w->flush(); rc != SQLITE_OK) return rc;
  // The commit that starts a restarted log over shrinks the file to journal_size_limit. For a
  // log of a GiB that ftruncate took ~300 ms inside the commit, with every write behind it
  // waiting; the blocks are reused by the next cycle anyway. Frames past the log's end carry
  // the old salt and are never read (SQLite's own default keeps the file at its size, too).
  // Truncating to zero (a TRUNCATE checkpoint) still happens.
  if (size > 0) return SQLITE_OK;
  return w->m()->xTruncate(w->real, size);
}
int walSync(sqlite3_file* f, int flags) {
  WalFile* w = wal(f);
  if (int rc = w->flush(); rc != SQLITE_OK) return rc;
  return w->m()->xSync(w->real, flags);
}
int walFileSize(sqlite3_file* f, sqlite3_int64* size) {
  WalFile* w = wal(f);
  if (int rc = w->flush(); rc != SQLITE_OK) return rc;
  return w->m()->xFileSize(w->real, size);
}
int walLock(sqlite3_file* f, int l) { return wal(f)->m()->xLock(wal(f)->real, l); }
int walUnlock(sqlite3_file* f, int l) { return wal(f)->m()->xUnlock(wal(f)->real, l); }
int walCheckReserved(sqlite3_file* f, int* out) {
  return wal(f)->m()->xCheckReservedLock(wal(f)->real, out);
}
int walFileControl(sqlite3_file* f, int op, void* arg) {
  WalFile* w = wal(f);
  if (int rc = w->flush(); rc != SQLITE_OK) return rc;
  return w->m()->xFileControl(w->real, op, arg);
}
int walSectorSize(sqlite3_file* f) { return wal(f)->m()->xSectorSize(wal(f)->real); }
int walDevice(sqlite3_file* f) { return wal(f)->m()->xDeviceCharacteristics(wal(f)->real); }

/// Where the real file lives inside our allocation for a WAL file.
constexpr std::size_t realOffset() {
  return (sizeof(WalFile) + alignof(std::max_align_t) - 1) / alignof(std::max_align_t) *
         alignof(std::max_align_t);
}

int shimOpen(sqlite3_vfs*, sqlite3_filename name, sqlite3_file* file, int flags, int* outFlags) {
  if (!(flags & SQLITE_OPEN_WAL)) return root->xOpen(root, name, file, flags, outFlags);
  auto* real = reinterpret_cast<sqlite3_file*>(reinterpret_cast<char*>(file) + realOffset());
  int rc = root->xOpen(root, name, real, flags, outFlags);
  if (rc != SQLITE_OK || !real->pMethods) {
    file->pMethods = nullptr;
    return rc;
  }
  auto* w = new (file) WalFile();
  w->real = real;
  w->base.pMethods = &walMethods;
  return SQLITE_OK;
}
int shimDelete(sqlite3_vfs*, const char* name, int syncDir) {
  return root->xDelete(root, name, syncDir);
}
int shimAccess(sqlite3_vfs*, const char* name, int flags, int* out) {
  return root->xAccess(root, name, flags, out);
}
int shimFullPathname(sqlite3_vfs*, const char* name, int n, char* out) {
  return root->xFullPathname(root, name, n, out);
}
void* shimDlOpen(sqlite3_vfs*, const char* name) { return root->xDlOpen(root, name); }
void shimDlError(sqlite3_vfs*, int n, char* out) { root->xDlError(root, n, out); }
void (*shimDlSym(sqlite3_vfs*, void* h, const char* sym))(void) {
  return root->xDlSym(root, h, sym);
}
void shimDlClose(sqlite3_vfs*, void* h) { root->xDlClose(root, h); }
int shimRandomness(sqlite3_vfs*, int n, char* out) { return root->xRandomness(root, n, out); }
int shimSleep(sqlite3_vfs*, int us) { return root->xSleep(root, us); }
int shimCurrentTime(sqlite3_vfs*, double* t) { return root->xCurrentTime(root, t); }
int shimGetLastError(sqlite3_vfs*, int n, char* out) { return root->xGetLastError(root, n, out); }
int shimCurrentTimeInt64(sqlite3_vfs*, sqlite3_int64* t) {
  return root->xCurrentTimeInt64(root, t);
}

void registerShim() {
  configureLibrary();
  root = sqlite3_vfs_find(nullptr);
  shim = sqlite3_vfs{};
  shim.iVersion = 2;
  shim.szOsFile = static_cast<int>(realOffset()) + root->szOsFile;
  shim.mxPathname = root->mxPathname;
  shim.zName = "rkg-wal-buffer";
  shim.xOpen = shimOpen;
  shim.xDelete = shimDelete;
  shim.xAccess = shimAccess;
  shim.xFullPathname = shimFullPathname;
  shim.xDlOpen = shimDlOpen;
  shim.xDlError = shimDlError;
  shim.xDlSym = shimDlSym;
  shim.xDlClose = shimDlClose;
  shim.xRandomness = shimRandomness;
  shim.xSleep = shimSleep;
  shim.xCurrentTime = shimCurrentTime;
  shim.xGetLastError = shimGetLastError;
  shim.xCurrentTimeInt64 = shimCurrentTimeInt64;
  // A WAL handle never maps shared memory or pages: version 1 methods are all it needs.
  walMethods = sqlite3_io_methods{};
  walMethods.iVersion = 1;
  walMethods.xClose = walClose;
  walMethods.xRead = walRead;
  walMethods.xWrite = walWrite;
  walMethods.xTruncate = walTruncate;
  walMethods.xSync = walSync;
  walMethods.xFileSize = walFileSize;
  walMethods.xLock = walLock;
  walMethods.xUnlock = walUnlock;
  walMethods.xCheckReservedLock = walCheckReserved;
  walMethods.xFileControl = walFileControl;
  walMethods.xSectorSize = walSectorSize;
  walMethods.xDeviceCharacteristics = walDevice;
  sqlite3_vfs_register(&shim, 0);
}

}  // namespace

const char* walBufferVfsName() {
  static std::once_flag once;
  std::call_once(once, registerShim);
  return shim.zName;
}

}  // namespace rkg::storage::detail
