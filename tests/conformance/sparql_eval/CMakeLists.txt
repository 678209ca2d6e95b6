# SPDX-License-Identifier: MIT
# W3C SPARQL 1.1 query-evaluation conformance: the rkg_sparql_eval runner and its ctest.
find_package(EXPAT REQUIRED)
add_executable(rkg_sparql_eval sparql_eval.cpp rdf_xml.cpp)
target_link_libraries(rkg_sparql_eval PRIVATE rkg_query rkg_sparql_test_manifest EXPAT::EXPAT)

# Fails on any failing test; skipped tests are listed with their reasons.
rkg_w3c_test(NAME conformance.sparql11.eval SUITE sparql11/manifest-all.ttl
             COMMAND rkg_sparql_eval ${RKG_W3C_DIR}/sparql11/manifest-all.ttl)
