# SPDX-License-Identifier: MIT
add_executable(rkg_query_results_tests
  format_test.cpp
  writer_test.cpp
  reader_test.cpp
  compare_test.cpp
  w3c_files_test.cpp
  alloc_counter.cpp
)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(rkg_query_results_tests PRIVATE rkg_query_results nlohmann_json::nlohmann_json
  GTest::gtest_main)
target_compile_definitions(rkg_query_results_tests PRIVATE
  RKG_W3C_DIR="${RKG_W3C_DIR}")
gtest_discover_tests(rkg_query_results_tests DISCOVERY_TIMEOUT 60)
