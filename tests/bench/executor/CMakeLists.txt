# SPDX-License-Identifier: MIT
# The executor benchmark of issue 5 (a plain binary; run `rkg_executor_bench --help`).
if(TARGET rkg_executor AND TARGET rkg_query)
  get_filename_component(rkg_source_root "${CMAKE_CURRENT_SOURCE_DIR}/../../.." ABSOLUTE)
  add_executable(rkg_executor_bench executor_bench.cpp)
  target_link_libraries(rkg_executor_bench PRIVATE rkg_executor rkg_query)
  target_compile_definitions(rkg_executor_bench PRIVATE RKG_SOURCE_DIR="${rkg_source_root}")
endif()

# The platform's wake-up latency for a periodic SCHED_FIFO thread (no rkg code).
add_executable(rkg_wake_latency wake_latency.cpp)
target_link_libraries(rkg_wake_latency PRIVATE Threads::Threads)
