# SPDX-License-Identifier: MIT
# Unit tests of the executor: routing events in the store, one transaction per tick,
# abstraction and knowledge-base union, cancellation, the task service.
if(TARGET rkg_executor)
  add_executable(rkg_executor_tests
    abstraction_test.cpp
    halt_test.cpp
    routing_test.cpp
    writer_test.cpp
    latency_histogram_test.cpp
    shared_queue_test.cpp
    service_test.cpp
    limits_test.cpp
    throughput_test.cpp
  )
  target_link_libraries(rkg_executor_tests PRIVATE rkg_executor GTest::gtest_main)
  gtest_discover_tests(rkg_executor_tests)
endif()

# The schema graph, checked with SPARQL through the query engine (tests only: the executor
# itself does not depend on query/).
if(TARGET rkg_executor AND TARGET rkg_query)
  get_filename_component(rkg_source_root "${CMAKE_CURRENT_SOURCE_DIR}/../../../.." ABSOLUTE)
  add_executable(rkg_executor_ontology_tests ontology_test.cpp)
  target_link_libraries(rkg_executor_ontology_tests PRIVATE rkg_executor rkg_query GTest::gtest_main)
  target_compile_definitions(rkg_executor_ontology_tests PRIVATE RKG_SOURCE_DIR="${rkg_source_root}")
  gtest_discover_tests(rkg_executor_ontology_tests)
endif()

# Each public header of executor/ and executor/task/ compiles on its own.
if(TARGET rkg_executor)
  get_filename_component(rkg_root "${CMAKE_CURRENT_SOURCE_DIR}/../../../.." ABSOLUTE)
  file(GLOB rkg_executor_headers CONFIGURE_DEPENDS "${rkg_root}/executor/*.h"
       "${rkg_root}/executor/task/*.h")
  set(rkg_executor_header_sources "")
  foreach(header ${rkg_executor_headers})
    file(RELATIVE_PATH include ${rkg_root} ${header})
    string(REGEX REPLACE "[/.]" "_" stem ${include})
    set(source "${CMAKE_CURRENT_BINARY_DIR}/header_check/${stem}.cpp")
    file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${include}\"\n")
    list(APPEND rkg_executor_header_sources ${source})
  endforeach()
  add_library(rkg_executor_header_check OBJECT ${rkg_executor_header_sources})
endif()
