// SPDX-License-Identifier: MIT
// Failures on the store's background threads, which have no caller to throw to.
#pragma once

#include <cstdint>
#include <exception>
#include <string_view>

namespace rkg::storage::detail {

/// Logs the `count`-th failure (1, 2, ...) of a background thread as one line on stderr,
/// "<3>thread: what: message (count so far)", written at once so that lines of threads never
/// interleave; "<3>" is the syslog priority "error" (journald reads it, as rkgd's own log).
/// The first ten failures are logged, then every thousandth: a thread that retries a broken
/// disk every few milliseconds must not flood the log. The caller counts (its stats).
void logBackgroundError(std::string_view thread, std::string_view what, const std::exception& e,
                        std::uint64_t count);

}  // namespace rkg::storage::detail
