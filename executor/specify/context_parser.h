// SPDX-License-Identifier: MIT
// Parses a task context ("move the apples to the basket") into an action and object mentions.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace rkg::executor::specify {

/// The action and the objects a context names.
struct ParsedContext {
  /// "Grasp", "Move" or empty (no known verb).
  std::string action;
  /// Object phrases in order; the grasped object first, a destination after it.
  std::vector<std::string> mentions;
};

/// Splits `context` into lower-case words, finds the verb and groups the remaining content
/// words into mentions, preferring the longest phrase of `phrases` (known multi-word labels
/// such as "marker pen"); words not in any phrase are single-word mentions. With `isNoun` (a
/// lexicon, e.g. WordNet), a run of content words between stop words is one noun phrase whose
/// mention is its longest suffix that is a phrase or a noun ("the ripe yellow tangerine" ->
/// "tangerine", "a tin can" -> "tin can"); a run with no such suffix is split as without it.
ParsedContext parseContext(std::string_view context, const std::vector<std::string>& phrases,
                           const std::function<bool(std::string_view)>& isNoun = {});

/// Lower case, ASCII.
std::string lowerCase(std::string_view text);

}  // namespace rkg::executor::specify
