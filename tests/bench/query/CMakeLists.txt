# SPDX-License-Identifier: MIT
# In-process query benchmark (not a test): `cmake --build BUILD --target bench_query`, or run
# tests/bench/query/query_bench.sh directly. Prints a markdown table of per-query medians.
if(TARGET rkg_query_bench)
  add_custom_target(bench_query
    COMMAND ${CMAKE_COMMAND} -E env BUILD=${CMAKE_BINARY_DIR}
            bash ${CMAKE_CURRENT_SOURCE_DIR}/query_bench.sh
    DEPENDS rkg_query_bench
    USES_TERMINAL)
endif()
