# SPDX-License-Identifier: MIT
if(TARGET rkg_query)
  add_executable(rkg_query_eval_tests operators_test.cpp hot_cache_test.cpp extension_test.cpp
                                      limits_test.cpp sideways_test.cpp)
  target_link_libraries(rkg_query_eval_tests PRIVATE rkg_query GTest::gtest_main)
  target_include_directories(rkg_query_eval_tests PRIVATE ${CMAKE_SOURCE_DIR})
  gtest_discover_tests(rkg_query_eval_tests TEST_PREFIX "query.eval.")
endif()
