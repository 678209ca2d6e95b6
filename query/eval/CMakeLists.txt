# SPDX-License-Identifier: MIT
# rkg_query_eval: physical operators over term ids, the planner, and expression evaluation.
add_library(rkg_query_eval
  context.cpp
  expression.cpp
  scan.cpp
  join.cpp
  modifiers.cpp
  path.cpp
  planner.cpp
  service.cpp
)
target_link_libraries(rkg_query_eval PUBLIC rkg_query_opt rkg_query_expr rkg_query_algebra rkg_storage)

# rkg_query_bench: in-process latency of query files (needs the engine library).
if(TARGET rkg_query_results)
  add_executable(rkg_query_bench tools/query_bench.cpp)
  target_link_libraries(rkg_query_bench PRIVATE rkg_query)
endif()
