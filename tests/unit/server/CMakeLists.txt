# SPDX-License-Identifier: MIT
add_executable(rkg_server_tests
  config_test.cpp
  protocol_test.cpp
  writer_queue_test.cpp
  endpoint_test.cpp
  query_pool_test.cpp
  connection_hub_test.cpp
  error_mapping_test.cpp
  negotiation_test.cpp
)
target_link_libraries(rkg_server_tests PRIVATE rkg_server GTest::gtest_main)
gtest_discover_tests(rkg_server_tests TEST_PREFIX "server." DISCOVERY_TIMEOUT 60)

# The systemd unit is valid (skipped when systemd-analyze is absent).
add_test(NAME server.systemd_unit_verifies
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/verify_unit.sh ${CMAKE_SOURCE_DIR}/deploy/rkgd.service)
set_tests_properties(server.systemd_unit_verifies PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
target_compile_definitions(rkg_server_tests PRIVATE RKG_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Each public header compiles on its own (no hidden include-order dependencies).
file(GLOB server_headers RELATIVE ${CMAKE_SOURCE_DIR}
     ${CMAKE_SOURCE_DIR}/server/*.h)
set(server_header_sources)
foreach(h ${server_headers})
  string(MAKE_C_IDENTIFIER ${h} id)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/header_${id}.cpp)
  file(WRITE ${src} "#include \"${h}\"\n#include \"${h}\"\nint header_${id}();\n")
  list(APPEND server_header_sources ${src})
endforeach()
add_library(rkg_server_header_check OBJECT ${server_header_sources})
target_link_libraries(rkg_server_header_check PRIVATE rkg_server)
add_dependencies(rkg_server_tests rkg_server_header_check)
