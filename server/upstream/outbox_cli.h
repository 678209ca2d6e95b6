// SPDX-License-Identifier: MIT
// `rkg outbox --db PATH [--rows N]`: what the replication outbox of a store holds.
#pragma once

#include <cstddef>
#include <string>

namespace rkg::server::upstream {

/// Prints the outbox's counts, the age of its oldest row and its first `rows` rows (as
/// N-Quads-like lines). Returns the exit status (0; 1 when the store has no outbox).
int printOutbox(const std::string& db, std::size_t rows);

}  // namespace rkg::server::upstream
