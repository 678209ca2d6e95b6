# SPDX-License-Identifier: MIT
# Storage benchmarks (plain binaries; never timed assertions).
add_executable(rkg_commit_bench commit_bench.cpp)
target_link_libraries(rkg_commit_bench PRIVATE rkg_storage)
add_executable(rkg_storage_load_bench load_bench.cpp)
target_link_libraries(rkg_storage_load_bench PRIVATE rkg_storage)
