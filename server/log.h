// SPDX-License-Identifier: MIT
// Journald-friendly logging: one line per event on stderr with a syslog "<N>" priority prefix.
#pragma once

#include <string_view>

namespace rkg::server {

enum class LogLevel { Error = 3, Warn = 4, Info = 6, Debug = 7 };

/// Messages above this level are dropped (default Info).
void setLogLevel(LogLevel level);
LogLevel logLevelFromName(std::string_view name);
bool logEnabled(LogLevel level);
/// Writes "<N>rkgd: message\n" in one write, so lines from threads never interleave.
void log(LogLevel level, std::string_view message);

}  // namespace rkg::server
