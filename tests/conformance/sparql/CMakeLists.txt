# SPDX-License-Identifier: MIT
# W3C SPARQL 1.1 conformance: a reusable manifest reader and the runner CLI.
add_library(rkg_sparql_test_manifest STATIC manifest.cpp)
target_link_libraries(rkg_sparql_test_manifest PUBLIC rkg_storage)

add_executable(rkg_sparql_conformance sparql_conformance.cpp)
target_link_libraries(rkg_sparql_conformance PRIVATE rkg_sparql_test_manifest rkg_query_algebra)

rkg_w3c_test(NAME conformance.sparql11 SUITE sparql11/manifest-all.ttl
             COMMAND rkg_sparql_conformance ${RKG_W3C_DIR}/sparql11/manifest-all.ttl)

add_executable(rkg_sparql_manifest_tests manifest_test.cpp)
target_link_libraries(rkg_sparql_manifest_tests PRIVATE rkg_sparql_test_manifest GTest::gtest_main)
gtest_discover_tests(rkg_sparql_manifest_tests TEST_PREFIX "conformance.sparql.")
