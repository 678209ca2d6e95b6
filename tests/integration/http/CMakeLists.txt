# SPDX-License-Identifier: MIT
# HTTP tests: each script starts a real rkgd on a free loopback port and drives it with
# Python's urllib (curl is not guaranteed to be installed).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(rkg_http_tests graph_store sparql_protocol security limits concurrency lifecycle connection
    idle_connections encoding)
set(rkg_with_executor 0)
if(TARGET rkg_executor)
  list(APPEND rkg_http_tests tasks hardening history_lifecycle)  # /tasks needs the executor
  set(rkg_with_executor 1)
endif()
foreach(t ${rkg_http_tests})
  add_test(NAME integration.http.${t}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${t}_test.py)
  set_tests_properties(integration.http.${t} PROPERTIES
    ENVIRONMENT "RKGD=$<TARGET_FILE:rkgd>;RKG=$<TARGET_FILE:rkg>;PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};RKG_WITH_EXECUTOR=${rkg_with_executor}"
    TIMEOUT 300)
endforeach()

# Real clients from Debian (python3-sparqlwrapper, python3-rdflib) under the system Python;
# skipped (77) when they are missing.
find_program(RKG_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(RKG_SYSTEM_PYTHON)
  add_test(NAME integration.http.real_clients
           COMMAND ${RKG_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/real_clients_test.py)
  set_tests_properties(integration.http.real_clients PROPERTIES
    ENVIRONMENT "RKGD=$<TARGET_FILE:rkgd>;PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}"
    SKIP_RETURN_CODE 77 TIMEOUT 120)
  # The W3C SPARQL Protocol and Graph Store Protocol manifests replayed against rkgd.
  add_test(NAME integration.http.w3c_protocol
           COMMAND ${RKG_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/w3c_protocol_test.py)
  set_tests_properties(integration.http.w3c_protocol PROPERTIES
    ENVIRONMENT "RKGD=$<TARGET_FILE:rkgd>;RKG_W3C_DIR=${RKG_W3C_DIR};PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}"
    SKIP_RETURN_CODE 77 TIMEOUT 180)
  add_test(NAME integration.http.w3c_graph_store
           COMMAND ${RKG_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/w3c_graph_store_test.py)
  set_tests_properties(integration.http.w3c_graph_store PROPERTIES
    ENVIRONMENT "RKGD=$<TARGET_FILE:rkgd>;RKG_W3C_DIR=${RKG_W3C_DIR};PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}"
    SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
