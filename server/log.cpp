// SPDX-License-Identifier: MIT
// The logger behind log.h.
#include "server/log.h"

#include <unistd.h>

#include <atomic>
#include <string>

namespace rkg::server {
namespace {
std::atomic<int> gLevel{static_cast<int>(LogLevel::Info)};
}

void setLogLevel(LogLevel level) { gLevel = static_cast<int>(level); }

LogLevel logLevelFromName(std::string_view n) {
  if (n == "error") return LogLevel::Error;
  if (n == "warn") return LogLevel::Warn;
  if (n == "debug") return LogLevel::Debug;
  return LogLevel::Info;
}

bool logEnabled(LogLevel level) { return static_cast<int>(level) <= gLevel.load(); }

void log(LogLevel level, std::string_view message) {
  if (!logEnabled(level)) return;
  std::string line = "<" + std::to_string(static_cast<int>(level)) + ">rkgd: ";
  for (char c : message) line += (c == '\n' || c == '\r') ? ' ' : c;
  line += '\n';
  [[maybe_unused]] auto n = ::write(STDERR_FILENO, line.data(), line.size());
}

}  // namespace rkg::server
