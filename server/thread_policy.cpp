// SPDX-License-Identifier: MIT
// rkgd's thread classes from its configuration.
#include "server/thread_policy.h"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace rkg::server {

ThreadPolicy threadPolicy(const ServerConfig& config) {
  ThreadPolicy p;
  p.realtimePriority = config.realtimePriority;
  p.queryIdle = !config.queryNiceOnly;
  p.queryNice = config.queryNice;
  return p;
}

void enterQueryClass(const ThreadPolicy& policy) {
  setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), policy.queryNice);
  if (!policy.queryIdle) return;
  sched_param none{};
  pthread_setschedparam(pthread_self(), SCHED_IDLE, &none);
  // ioprio_set(IOPRIO_WHO_PROCESS, this thread, IOPRIO_CLASS_IDLE): no glibc wrapper.
  constexpr int kWhoProcess = 1, kClassIdle = 3, kClassShift = 13;
  syscall(SYS_ioprio_set, kWhoProcess, 0, kClassIdle << kClassShift);
}

}  // namespace rkg::server
