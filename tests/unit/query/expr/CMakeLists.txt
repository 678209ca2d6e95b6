# SPDX-License-Identifier: MIT
add_executable(rkg_query_expr_tests
  decimal_test.cpp
  value_test.cpp
  operators_test.cpp
  functions_test.cpp
  extension_test.cpp
  order_aggregate_test.cpp
)
target_link_libraries(rkg_query_expr_tests PRIVATE rkg_query_expr GTest::gtest_main)
gtest_discover_tests(rkg_query_expr_tests TEST_PREFIX "query.expr.")
