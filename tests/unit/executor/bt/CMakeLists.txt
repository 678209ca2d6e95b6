# SPDX-License-Identifier: MIT
# Unit tests of the behaviour-tree engine, the ontology files, and a check that each header
# of executor/bt compiles on its own.
add_executable(rkg_bt_tests
  control_test.cpp
  decorators_test.cpp
  leaves_test.cpp
  parallel_test.cpp
  registry_test.cpp
  trace_test.cpp
)
target_link_libraries(rkg_bt_tests PRIVATE rkg_bt GTest::gtest_main)
gtest_discover_tests(rkg_bt_tests)

# Each header compiles on its own.
get_filename_component(rkg_root "${CMAKE_CURRENT_SOURCE_DIR}/../../../.." ABSOLUTE)
file(GLOB rkg_bt_headers CONFIGURE_DEPENDS "${rkg_root}/executor/bt/*.h"
     "${rkg_root}/executor/bt/detail/*.h")
set(rkg_bt_header_sources "")
foreach(header ${rkg_bt_headers})
  file(RELATIVE_PATH include ${rkg_root} ${header})
  string(REGEX REPLACE "[/.]" "_" stem ${include})
  set(source "${CMAKE_CURRENT_BINARY_DIR}/header_check/${stem}.cpp")
  file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${include}\"\n")
  list(APPEND rkg_bt_header_sources ${source})
endforeach()
add_library(rkg_bt_header_check OBJECT ${rkg_bt_header_sources})

# The ontology files, parsed with the project's RDF parser.
if(TARGET rkg_storage)
  add_executable(rkg_ontology_tests ontology_test.cpp)
  target_link_libraries(rkg_ontology_tests PRIVATE rkg_bt rkg_storage GTest::gtest_main)
  target_compile_definitions(rkg_ontology_tests PRIVATE RKG_SOURCE_DIR="${rkg_root}")
  gtest_discover_tests(rkg_ontology_tests)
endif()
