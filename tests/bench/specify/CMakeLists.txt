# SPDX-License-Identifier: MIT
# Table I of the paper on the evaluation set: recall per task context and method.
add_executable(rkg_specify_bench specify_bench.cpp)
target_link_libraries(rkg_specify_bench PRIVATE rkg_specify)
target_compile_definitions(rkg_specify_bench PRIVATE
  RKG_SPECIFY_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# WordNet's conversion and load, and canonicalization through it.
add_executable(rkg_wordnet_bench wordnet_bench.cpp)
target_link_libraries(rkg_wordnet_bench PRIVATE rkg_specify)
