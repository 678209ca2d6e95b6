# SPDX-License-Identifier: MIT
add_executable(rkg_storage_tests
  term_test.cpp
  term_id_test.cpp
  iri_test.cpp
  rdf_syntax_test.cpp
  quad_store_test.cpp
  bulk_loader_test.cpp
  isomorphism_test.cpp
  wal_test.cpp
  hot_cache_test.cpp
  error_test.cpp
  nesting_test.cpp
  clock_test.cpp
  commit_observer_test.cpp
  backup_test.cpp
)
target_link_libraries(rkg_storage_tests PRIVATE rkg_storage GTest::gtest_main)
gtest_discover_tests(rkg_storage_tests TEST_PREFIX "storage." DISCOVERY_TIMEOUT 60)

# Each public header compiles on its own (no hidden include-order dependencies).
file(GLOB storage_headers RELATIVE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/storage/*.h)
set(header_sources)
foreach(h ${storage_headers})
  string(MAKE_C_IDENTIFIER ${h} id)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/header_${id}.cpp)
  file(WRITE ${src} "#include \"${h}\"\n#include \"${h}\"\nint header_${id}();\n")
  list(APPEND header_sources ${src})
endforeach()
add_library(rkg_storage_header_check OBJECT ${header_sources})
add_dependencies(rkg_storage_tests rkg_storage_header_check)
