# SPDX-License-Identifier: MIT
# W3C SPARQL 1.1 Update conformance (approved update-evaluation and update-syntax tests).
add_executable(rkg_update_conformance w3c_update_runner.cpp)
target_link_libraries(rkg_update_conformance PRIVATE rkg_query_update rkg_sparql_test_manifest)
rkg_w3c_test(NAME conformance.sparql11.update SUITE sparql11/manifest-sparql11-update.ttl
             COMMAND rkg_update_conformance ${RKG_W3C_DIR}/sparql11/manifest-sparql11-update.ttl)
