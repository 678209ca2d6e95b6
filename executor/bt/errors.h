// SPDX-License-Identifier: MIT
// Exceptions of the behaviour-tree engine.
#pragma once

#include "executor/error.h"

namespace rkg::executor::bt {

/// Base of every error the engine throws.
class BtError : public ExecutorError {
 public:
  using ExecutorError::ExecutorError;
};

/// An invalid tree description: unknown node type, wrong number of children, bad or unknown
/// parameter, duplicate node name. The message names the node and the problem, so that it
/// can be returned to whoever submitted the tree.
class BuildError : public BtError {
 public:
  using BtError::BtError;
};

/// A tree description past one of the TreeLimits (spec.h); the message names the limit and
/// its value, e.g. "the tree is deeper than max-tree-depth 64".
class TreeLimitExceeded : public BuildError {
 public:
  using BuildError::BuildError;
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
