# SPDX-License-Identifier: MIT
add_executable(rkg_query_parse_tests lexer_test.cpp parser_test.cpp update_test.cpp)
target_link_libraries(rkg_query_parse_tests PRIVATE rkg_query_parse GTest::gtest_main)
gtest_discover_tests(rkg_query_parse_tests TEST_PREFIX "query.parse.")

