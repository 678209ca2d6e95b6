# SPDX-License-Identifier: MIT
# Fleet (issue 16): the outbox and the shipper against an in-process upstream (unit level), and
# the fleet test: three rkgd robots replicating to a Virtuoso that goes down and comes back.
add_executable(rkg_fleet_tests shipper_test.cpp service_test.cpp)
target_link_libraries(rkg_fleet_tests PRIVATE rkg_server rkg_query_parse rkg_query_update
                                              GTest::gtest_main)
gtest_discover_tests(rkg_fleet_tests TEST_PREFIX "fleet." DISCOVERY_TIMEOUT 60)

# Three robots, Virtuoso down 10 s and one robot SIGKILLed meanwhile (RKG_FLEET_OUTAGE=30 for the
# issue's 30 s; tests/bench/fleet runs that variant). Skipped (77) without Virtuoso.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
if(TARGET rkg_executor)
  add_test(NAME integration.fleet.replication
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fleet_test.py)
  set_tests_properties(integration.fleet.replication PROPERTIES
    ENVIRONMENT "RKGD=$<TARGET_FILE:rkgd>;RKG=$<TARGET_FILE:rkg>"
    SKIP_RETURN_CODE 77 TIMEOUT 600)
endif()

# The W3C sparql11 federation manifests (service, syntax-fed) against local rkgd endpoints
# loaded with the manifests' data. Skipped (77) without RKG_W3C_DIR.
if(TARGET rkgd)
  add_test(NAME conformance.sparql11.federation
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/w3c_federation_test.py)
  set_tests_properties(conformance.sparql11.federation PROPERTIES
    ENVIRONMENT "RKGD=$<TARGET_FILE:rkgd>;RKG=$<TARGET_FILE:rkg>;RKG_W3C_DIR=${RKG_W3C_DIR}"
    SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()
