// SPDX-License-Identifier: MIT
// Which scheduling class each of rkgd's threads runs in: the one place that decides it.
#pragma once

#include "server/config.h"

namespace rkg::server {

/// The writer thread and the executor (while it ticks in real time) must keep their rate
/// while many clients query: they run in SCHED_FIFO. HTTP threads stay in the normal class.
/// Query threads yield to all of them: SCHED_IDLE (a waking writer or HTTP thread preempts
/// them at once, where a nice 19 thread keeps the CPU for the rest of its slice) and the idle
/// I/O class, or nice 19 alone with query-nice-only.
struct ThreadPolicy {
  int realtimePriority = 5;  ///< SCHED_FIFO priority of writer and executor (0: normal class)
  int queryNice = 19;
  bool queryIdle = true;  ///< SCHED_IDLE and the idle I/O class for query threads
};

/// The policy `config` asks for (realtime-priority, query-nice-only, query-nice).
ThreadPolicy threadPolicy(const ServerConfig& config);

/// Puts the calling thread into the query class of `policy`.
void enterQueryClass(const ThreadPolicy& policy);

}  // namespace rkg::server
