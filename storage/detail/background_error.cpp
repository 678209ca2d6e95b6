// SPDX-License-Identifier: MIT
// One line on stderr per logged background failure.
#include "storage/detail/background_error.h"

#include <unistd.h>

#include <string>

namespace rkg::storage::detail {

void logBackgroundError(std::string_view thread, std::string_view what, const std::exception& e,
                        std::uint64_t count) {
  if (count > 10 && count % 1000 != 0) return;
  std::string line = "<3>";
  line += thread;
  line += ": ";
  line += what;
  line += ": ";
  line += e.what();
  line +=
      " (" + std::to_string(count) + (count == 1 ? " failure so far)\n" : " failures so far)\n");
  // One write(2): the line is never split among other threads' output.
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, line.data(), line.size());
}

}  // namespace rkg::storage::detail
