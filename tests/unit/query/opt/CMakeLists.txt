# SPDX-License-Identifier: MIT
add_executable(rkg_query_opt_tests passes_test.cpp)
target_link_libraries(rkg_query_opt_tests PRIVATE rkg_query_opt rkg_query_parse GTest::gtest_main)
gtest_discover_tests(rkg_query_opt_tests TEST_PREFIX "query.opt.")

if(TARGET rkg_query)
  add_executable(rkg_query_explain_tests explain_golden_test.cpp)
  target_link_libraries(rkg_query_explain_tests PRIVATE rkg_query GTest::gtest_main)
  target_include_directories(rkg_query_explain_tests PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(rkg_query_explain_tests
    PRIVATE RKG_OPT_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
  gtest_discover_tests(rkg_query_explain_tests TEST_PREFIX "query.opt.")
endif()
