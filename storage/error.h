// SPDX-License-Identifier: MIT
// Storage-layer errors: every one derives from StorageError, so a caller can catch the layer's
// failures in one place (the server maps each kind to an HTTP status; catch the derived ones
// first).
#pragma once

#include <stdexcept>
#include <string>

namespace rkg::storage {

/// A failure of the storage layer: the database underneath (I/O, corruption, misuse of a
/// transaction), or one of the more specific errors below.
class StorageError : public std::runtime_error {
 public:
  explicit StorageError(const std::string& message) : std::runtime_error(message) {}
};

/// Bad RDF input: the message says what is wrong, `line` and `column` (1-based) say where.
class SyntaxError : public StorageError {
 public:
  SyntaxError(const std::string& message, unsigned line, unsigned column)
      : StorageError(message), line(line), column(column) {}
  unsigned line;
  unsigned column;
};

/// Thrown into the futures of writes submitted after WriterQueue::stop().
class WriterStopped : public StorageError {
 public:
  WriterStopped() : StorageError("the store is shutting down") {}
};

}  // namespace rkg::storage
