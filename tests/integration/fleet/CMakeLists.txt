# SPDX-License-Identifier: MIT
# Fleet (issue 16): the outbox and the shipper against an in-process upstream (unit level), and
# the fleet test: three rkgd robots replicating to a Virtuoso that goes down and comes back.
add_executable(rkg_fleet_tests shipper_test.cpp)
target_link_libraries(rkg_fleet_tests PRIVATE rkg_server rkg_query_parse rkg_query_update
                                              GTest::gtest_main)
gtest_discover_tests(rkg_fleet_tests TEST_PREFIX "fleet." DISCOVERY_TIMEOUT 60)
