# SPDX-License-Identifier: MIT
add_executable(rkg_storage_tests
  term_test.cpp
  term_id_test.cpp
  iri_test.cpp
  rdf_syntax_test.cpp
  quad_store_test.cpp
  bulk_loader_test.cpp
  isomorphism_test.cpp
)
target_link_libraries(rkg_storage_tests PRIVATE rkg_storage GTest::gtest_main)
gtest_discover_tests(rkg_storage_tests TEST_PREFIX "storage." DISCOVERY_TIMEOUT 60)
