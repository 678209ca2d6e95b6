// SPDX-License-Identifier: MIT
// Storage-layer errors.
#pragma once

#include <stdexcept>
#include <string>

namespace rkg::storage {

/// A failure of the database underneath (I/O, corruption, misuse of a transaction).
class StorageError : public std::runtime_error {
 public:
  explicit StorageError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace rkg::storage
