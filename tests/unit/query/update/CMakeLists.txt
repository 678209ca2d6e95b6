# SPDX-License-Identifier: MIT
if(TARGET rkg_query_update)
  add_executable(rkg_query_update_tests update_test.cpp)
  target_link_libraries(rkg_query_update_tests PRIVATE rkg_query_update GTest::gtest_main)
  gtest_discover_tests(rkg_query_update_tests TEST_PREFIX "query.update.")

  # Each public header of query/update compiles on its own.
  file(GLOB update_headers RELATIVE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/query/update/*.h)
  set(update_header_sources)
  foreach(h ${update_headers})
    string(MAKE_C_IDENTIFIER ${h} id)
    set(src ${CMAKE_CURRENT_BINARY_DIR}/header_${id}.cpp)
    file(WRITE ${src} "#include \"${h}\"\n#include \"${h}\"\nint header_${id}();\n")
    list(APPEND update_header_sources ${src})
  endforeach()
  add_library(rkg_query_update_header_check OBJECT ${update_header_sources})
  target_link_libraries(rkg_query_update_header_check PRIVATE rkg_query_update)
  add_dependencies(rkg_query_update_tests rkg_query_update_header_check)
endif()
