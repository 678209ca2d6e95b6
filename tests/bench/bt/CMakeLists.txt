# SPDX-License-Identifier: MIT
# Behaviour-tree tick cost (Google Benchmark; skipped when the library is not installed).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(rkg_bt_bench tick_bench.cpp)
  target_link_libraries(rkg_bt_bench PRIVATE rkg_bt benchmark::benchmark)
else()
  message(STATUS "Google Benchmark not found: tests/bench/bt skipped")
endif()
