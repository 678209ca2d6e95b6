// SPDX-License-Identifier: MIT
// The PatternEvaluator of updates over the query engine's planner and operators.
#pragma once

#include <memory>

#include "query/update/update.h"

namespace rkg::query::update {

/// Matches WHERE clauses with query/eval (optimizer, physical plan, operators) inside the
/// update's own transaction, so an update sees the effects of the operations before it.
std::unique_ptr<PatternEvaluator> makeEngineEvaluator();

}  // namespace rkg::query::update
