// SPDX-License-Identifier: MIT
// A SQLite VFS shim that turns a commit's many small WAL writes into one write.
#pragma once

namespace rkg::storage::detail {

/// The name of a VFS that forwards everything to the default VFS except writes to write-ahead
/// logs: those are gathered in memory and written with one pwrite when the commit frame's
/// page arrives (and before any read, sync, size query or truncation of the log). SQLite
/// publishes a commit in the shared wal-index only after its frames are written, so readers
/// and a crash see exactly what they would without the shim; a lone commit of ~30 pages costs
/// one system call instead of ~60. Writes at the log's end are padded with zeros to a 4 KiB
/// block boundary, so that the kernel never reads a block back inside a commit. A commit's
/// shrinking of the log to journal_size_limit is
/// skipped (the file keeps its size, as SQLite's default; truncating to zero still works).
/// Registered on first use; thread-safe.
const char* walBufferVfsName();

}  // namespace rkg::storage::detail
