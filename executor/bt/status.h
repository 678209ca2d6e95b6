// SPDX-License-Identifier: MIT
// The values a behaviour-tree node returns and the kinds of node there are.
#pragma once

#include <cstdint>
#include <string_view>

namespace rkg::executor::bt {

/// What a node returned from its last tick. `Idle` means not ticked since the last reset or
/// halt; a tick never returns it.
enum class Status : std::uint8_t { Idle, Running, Success, Failure };

/// The four kinds of node; the kind fixes how many children a node has (leaves none,
/// decorators one, control nodes one or more).
enum class NodeKind : std::uint8_t { Action, Condition, Decorator, Control };

/// How a node routes the tick to its children, which is what the conceptualizer turns into
/// event links: `Sequential` children follow each other (kgs:nextEvent), `Concurrent` children
/// are ticked side by side (kgs:hasConcurrentEvent from the parent).
enum class Routing : std::uint8_t { None, Single, Sequential, Concurrent };

std::string_view toString(Status status);
std::string_view toString(NodeKind kind);
std::string_view toString(Routing routing);

/// True for Success and Failure.
constexpr bool isCompleted(Status s) { return s == Status::Success || s == Status::Failure; }

}  // namespace rkg::executor::bt
