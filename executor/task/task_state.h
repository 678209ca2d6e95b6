// SPDX-License-Identifier: MIT
// The states of a task (kgs:hasTaskState kgs:<state>): one enum, spelled once.
#pragma once

#include <optional>
#include <string_view>

namespace rkg::executor::task {

enum class TaskState { Queued, Executing, Succeeded, Failed, Cancelled };

/// The local name of the state's IRI: "Queued", "Executing", ...
constexpr std::string_view toString(TaskState state) {
  switch (state) {
    case TaskState::Queued:
      return "Queued";
    case TaskState::Executing:
      return "Executing";
    case TaskState::Succeeded:
      return "Succeeded";
    case TaskState::Failed:
      return "Failed";
    case TaskState::Cancelled:
      return "Cancelled";
  }
  return "Failed";
}

/// The state named `localName` (as toString spells it), or nullopt.
constexpr std::optional<TaskState> parseTaskState(std::string_view localName) {
  for (TaskState s : {TaskState::Queued, TaskState::Executing, TaskState::Succeeded,
                      TaskState::Failed, TaskState::Cancelled})
    if (toString(s) == localName) return s;
  return std::nullopt;
}

/// Succeeded, Failed and Cancelled: the task will not change again.
constexpr bool isFinal(TaskState state) {
  return state == TaskState::Succeeded || state == TaskState::Failed ||
         state == TaskState::Cancelled;
}

}  // namespace rkg::executor::task
