// SPDX-License-Identifier: MIT
// Blackboard's out-of-line parts: look-ups that do not depend on the value type, and errors.
#include "executor/bt/blackboard.h"

namespace rkg::executor::bt {

const std::type_info& Blackboard::typeOf(std::string_view key) const {
  auto it = entries_.find(key);
  return it == entries_.end() ? typeid(void) : it->second.type();
}

bool Blackboard::erase(std::string_view key) {
  auto it = entries_.find(key);
  if (it == entries_.end()) return false;
  entries_.erase(it);
  return true;
}

std::vector<std::string> Blackboard::keys() const {
  std::vector<std::string> out;
  out.reserve(entries_.size());
  for (const auto& [key, value] : entries_) out.push_back(key);
  return out;
}

void Blackboard::throwMissing(std::string_view key) {
  throw BlackboardError("blackboard has no entry '" + std::string(key) + "'");
}

void Blackboard::throwWrongType(std::string_view key, const std::type_info& stored,
                                const std::type_info& wanted) {
  throw BlackboardError("blackboard entry '" + std::string(key) + "' holds a " + stored.name() +
                        ", not a " + wanted.name());
}

}  // namespace rkg::executor::bt
