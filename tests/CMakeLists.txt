# SPDX-License-Identifier: MIT
# Test tree: unit/<module> mirrors the sources; conformance runs W3C manifests;
# integration starts a real rkgd; bench holds benchmarks (never timed assertions).
find_package(GTest REQUIRED)
include(GoogleTest)

# The W3C suites live beside the checkout in ../shared/w3c (read-only).
set(RKG_W3C_DIR "${CMAKE_SOURCE_DIR}/../shared/w3c" CACHE PATH "W3C test suites")

foreach(dir unit/storage unit/query unit/drivers unit/executor unit/server conformance integration bench)
  get_filename_component(leaf ${dir} NAME)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND
     (NOT RKG_ONLY OR leaf IN_LIST RKG_ONLY OR NOT dir MATCHES "^unit/"))
    add_subdirectory(${dir})
  endif()
endforeach()
