// SPDX-License-Identifier: MIT
// The executor layer's exceptions: ExecutorError is the base of every error it throws (the
// behaviour-tree engine's BtError, the task graphs' TaskGraphError, the task service's
// TaskError). Only TaskError reaches the server, which maps its kind to a status.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace rkg::executor {

class ExecutorError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Why the task service refused a request (the server maps kinds to statuses).
enum class TaskErrorKind {
  Invalid,     ///< the submission or the request is malformed or breaks a limit
  NotFound,    ///< no such task
  Conflict,    ///< the id is taken, or the task is finished and cannot be cancelled
  Unavailable  ///< the executor cannot take the request now
};

constexpr std::string_view toString(TaskErrorKind kind) {
  switch (kind) {
    case TaskErrorKind::Invalid:
      return "Invalid";
    case TaskErrorKind::NotFound:
      return "NotFound";
    case TaskErrorKind::Conflict:
      return "Conflict";
    case TaskErrorKind::Unavailable:
      return "Unavailable";
  }
  return "Invalid";
}

/// A request the task service refuses; what() names the JSON path or node IRI and the
/// problem (for a limit: the limit's name and value).
class TaskError : public ExecutorError {
 public:
  using Kind = TaskErrorKind;
  TaskError(TaskErrorKind kind, const std::string& message) : ExecutorError(message), kind_(kind) {}
  TaskErrorKind kind() const { return kind_; }

 private:
  TaskErrorKind kind_;
};

}  // namespace rkg::executor
