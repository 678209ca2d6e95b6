// SPDX-License-Identifier: MIT
// Online backup: a consistent copy of a live store in one file while writes go on.
#pragma once

#include <cstdint>
#include <string>

#include "storage/quad_store.h"

namespace rkg::storage {

struct BackupOptions {
  /// Replace `outFile` if it exists (otherwise that is a StorageError).
  bool overwrite = false;
};

struct BackupResult {
  /// The data version the copy holds (Snapshot::dataVersion of its snapshot; 0 for a file
  /// without the counter).
  std::uint64_t dataVersion = 0;
  std::uint64_t bytes = 0;  ///< size of the file written
  double seconds = 0;       ///< wall time
};

/// Copies `store` as one snapshot into `outFile`: a store file of its own (no -wal beside it)
/// that QuadStore opens, holding exactly the data of `dataVersion`. Writers are never blocked
/// (the copy reads a WAL snapshot of its own, like a long query: while it runs the log cannot
/// restart). The copy is written under a temporary name in the same folder, synced and renamed
/// into place, so `outFile` is whole or absent. Throws StorageError.
BackupResult backup(const QuadStore& store, const std::string& outFile, BackupOptions options = {});

}  // namespace rkg::storage
