// SPDX-License-Identifier: MIT
// Names of statuses, node kinds and routings.
#include "executor/bt/status.h"

namespace rkg::executor::bt {

std::string_view toString(Status status) {
  switch (status) {
    case Status::Idle:
      return "Idle";
    case Status::Running:
      return "Running";
    case Status::Success:
      return "Success";
    case Status::Failure:
      return "Failure";
  }
  return "?";
}

std::string_view toString(NodeKind kind) {
  switch (kind) {
    case NodeKind::Action:
      return "Action";
    case NodeKind::Condition:
      return "Condition";
    case NodeKind::Decorator:
      return "Decorator";
    case NodeKind::Control:
      return "Control";
  }
  return "?";
}

std::string_view toString(Routing routing) {
  switch (routing) {
    case Routing::None:
      return "None";
    case Routing::Single:
      return "Single";
    case Routing::Sequential:
      return "Sequential";
    case Routing::Concurrent:
      return "Concurrent";
  }
  return "?";
}

}  // namespace rkg::executor::bt
