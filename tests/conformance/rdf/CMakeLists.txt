# SPDX-License-Identifier: MIT
add_executable(rkg_rdf_conformance rdf_conformance.cpp)
target_link_libraries(rkg_rdf_conformance PRIVATE rkg_storage)
rkg_w3c_test(NAME conformance.rdf11 SUITE rdf11
             COMMAND rkg_rdf_conformance ${RKG_W3C_DIR}/rdf11/rdf-n-triples
                     ${RKG_W3C_DIR}/rdf11/rdf-n-quads ${RKG_W3C_DIR}/rdf11/rdf-turtle
                     ${RKG_W3C_DIR}/rdf11/rdf-trig)
