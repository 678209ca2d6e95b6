# SPDX-License-Identifier: MIT
# Test tree: unit/<module> mirrors the sources; conformance runs W3C manifests;
# integration starts a real rkgd; bench holds benchmarks (never timed assertions).
find_package(GTest REQUIRED)
include(GoogleTest)

# The W3C suites (rdf11/, sparql11/) are not part of the repository. RKG_W3C_DIR points at
# them: -DRKG_W3C_DIR=..., else the environment's RKG_W3C_DIR, else ../shared/w3c beside the
# checkout. Without them their tests are reported as skipped (deploy/test.sh lists them).
if(DEFINED ENV{RKG_W3C_DIR})
  set(rkg_w3c_default "$ENV{RKG_W3C_DIR}")
else()
  get_filename_component(rkg_w3c_default "${CMAKE_SOURCE_DIR}/../shared/w3c" ABSOLUTE)
endif()
set(RKG_W3C_DIR "${rkg_w3c_default}" CACHE PATH "W3C test suites (the folder holding rdf11/ and sparql11/)")

# rkg_w3c_test(NAME name SUITE path-under-RKG_W3C_DIR COMMAND ...): the test when the suite is
# there, else a test of the same name that ctest reports as skipped, naming RKG_W3C_DIR.
function(rkg_w3c_test)
  cmake_parse_arguments(arg "" "NAME;SUITE" "COMMAND" ${ARGN})
  if(EXISTS "${RKG_W3C_DIR}/${arg_SUITE}")
    add_test(NAME ${arg_NAME} COMMAND ${arg_COMMAND})
  else()
    add_test(NAME ${arg_NAME}
             COMMAND ${CMAKE_COMMAND} -E echo
                     "SKIPPED: no W3C suite at ${RKG_W3C_DIR}/${arg_SUITE}; set RKG_W3C_DIR (cmake -D or the environment) to the folder holding rdf11/ and sparql11/")
    set_tests_properties(${arg_NAME} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIPPED:")
  endif()
endfunction()

foreach(dir unit/storage unit/query unit/drivers unit/executor unit/server conformance integration bench)
  get_filename_component(leaf ${dir} NAME)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND
     (NOT RKG_ONLY OR leaf IN_LIST RKG_ONLY OR NOT dir MATCHES "^unit/"))
    add_subdirectory(${dir})
  endif()
endforeach()

# libFuzzer targets (tests/fuzz/README.md), only in a clang build with RKG_FUZZ.
if(RKG_FUZZ AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/CMakeLists.txt)
  add_subdirectory(fuzz)
endif()
