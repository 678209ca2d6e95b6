// SPDX-License-Identifier: MIT
// Exceptions of the behaviour-tree engine.
#pragma once

#include <stdexcept>

namespace rkg::executor::bt {

/// Base of every error the engine throws.
class BtError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An invalid tree description: unknown node type, wrong number of children, bad or unknown
/// parameter, duplicate node name. The message names the node and the problem, so that it
/// can be returned to whoever submitted the tree.
class BuildError : public BtError {
 public:
  using BtError::BtError;
};

/// A blackboard entry is missing or holds a value of another type.
class BlackboardError : public BtError {
 public:
  using BtError::BtError;
};

/// A node broke the tick contract (returned Idle, or a condition returned Running).
class TickError : public BtError {
 public:
  using BtError::BtError;
};

}  // namespace rkg::executor::bt
