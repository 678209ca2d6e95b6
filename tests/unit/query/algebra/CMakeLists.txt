# SPDX-License-Identifier: MIT
add_executable(rkg_query_algebra_tests algebra_test.cpp golden_test.cpp)
target_link_libraries(rkg_query_algebra_tests PRIVATE rkg_query_algebra GTest::gtest_main)
target_compile_definitions(rkg_query_algebra_tests
  PRIVATE RKG_ALGEBRA_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
gtest_discover_tests(rkg_query_algebra_tests TEST_PREFIX "query.algebra.")
