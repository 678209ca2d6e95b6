// SPDX-License-Identifier: MIT
// The machine's floor for a periodic real-time thread: a SCHED_FIFO thread sleeps to absolute
// deadlines 1 ms apart and reports how late it woke. Run it alone, then beside
// rkg_executor_bench, to tell the platform's wake-up latency from rkg's.
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  int priority = 50, count = 20000, spinMicros = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--priority") {
      priority = std::atoi(argv[i + 1]);
    } else if (a == "--spin-us") {
      spinMicros = std::max(0, std::atoi(argv[i + 1]));
    } else if (a == "--count") {
      count = std::max(100, std::atoi(argv[i + 1]));
    } else {
      std::fprintf(
          stderr,
          "rkg_wake_latency [--priority N (50; 0: normal class)] [--count N] [--spin-us N (0: "
          "sleep to the deadline; N: sleep to N us before it, then poll the clock)]\n");
      return 2;
    }
  }
  if (priority > 0) {
    sched_param p{};
    p.sched_priority = priority;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) != 0)
      std::fprintf(stderr, "SCHED_FIFO %d not permitted: normal class\n", priority);
  }
  std::vector<long> late;
  late.reserve(static_cast<std::size_t>(count));
  timespec due{};
  clock_gettime(CLOCK_MONOTONIC, &due);
  for (int i = 0; i < count; ++i) {
    due.tv_nsec += 1000000;
    if (due.tv_nsec >= 1000000000) {
      due.tv_nsec -= 1000000000;
      ++due.tv_sec;
    }
    timespec wake = due;
    wake.tv_nsec -= spinMicros * 1000L;
    while (wake.tv_nsec < 0) {
      wake.tv_nsec += 1000000000;
      --wake.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr);
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    while (spinMicros > 0 &&
           (now.tv_sec < due.tv_sec || (now.tv_sec == due.tv_sec && now.tv_nsec < due.tv_nsec)))
      clock_gettime(CLOCK_MONOTONIC, &now);
    late.push_back((now.tv_sec - due.tv_sec) * 1000000000L + (now.tv_nsec - due.tv_nsec));
  }
  std::sort(late.begin(), late.end());
  auto at = [&](double q) { return late[static_cast<std::size_t>(q * (late.size() - 1))] / 1e6; };
  std::printf(
      "%d wake-ups 1 ms apart: late p50 %.3f ms, p99 %.3f ms, p99.9 %.3f ms, max %.3f ms; "
      "%ld later than 2 ms\n",
      count, at(0.5), at(0.99), at(0.999), late.back() / 1e6,
      static_cast<long>(
          std::count_if(late.begin(), late.end(), [](long x) { return x > 2000000; })));
}
