# SPDX-License-Identifier: MIT
# Table I of the paper on the evaluation set: recall per task context and method.
add_executable(rkg_specify_bench specify_bench.cpp)
target_link_libraries(rkg_specify_bench PRIVATE rkg_specify)
