# SPDX-License-Identifier: MIT
# rkg: robot knowledge-graph server. One library per module; dependencies point
# server -> executor -> query -> storage, and drivers know nothing of RDF.
cmake_minimum_required(VERSION 3.25)
project(rkg VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RKG_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(RKG_BUILD_TESTS "Build the test suite" ON)
option(RKG_WITH_KORTEX "Build the real Kinova Kortex driver (needs the Kortex SDK)" OFF)
set(RKG_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")
option(RKG_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; see tests/fuzz/README.md)" OFF)
# Partial builds: -DRKG_ONLY="server" builds a SPARQL-only rkgd and rkg (no executor, drivers
# or robot routes); the modules a listed one needs are added (see the closure below).
set(RKG_ONLY "" CACHE STRING "Build only these module folders and what they need (empty: all)")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
# GCC 12 reports false -Wrestrict positives inside std::string operator+ at -O3 (GCC PR 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-Wno-restrict)
endif()
if(RKG_WERROR)
  add_compile_options(-Werror)
endif()
if(RKG_SANITIZE)
  add_compile_options(-fsanitize=${RKG_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${RKG_SANITIZE})
endif()
if(RKG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "RKG_FUZZ needs clang (CC=clang CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # Everything is instrumented for coverage and sanitized; a UB report stops the run like a
  # crash. Only the fuzz targets link libFuzzer's main (-fsanitize=fuzzer, tests/fuzz).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(SERD REQUIRED IMPORTED_TARGET serd-0)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)

# Headers are included as "module/header.h" from the repository root.
include_directories(${CMAKE_CURRENT_SOURCE_DIR})

# What each module needs; the server's executor is optional (absent: no /tasks, /robot).
set(RKG_NEEDS_query storage)
set(RKG_NEEDS_executor storage query drivers)
set(RKG_NEEDS_server storage query)
if(RKG_ONLY)
  set(_rkg_only ${RKG_ONLY})
  foreach(_pass 1 2 3)
    foreach(module IN LISTS _rkg_only)
      list(APPEND _rkg_only ${RKG_NEEDS_${module}})
    endforeach()
  endforeach()
  list(REMOVE_DUPLICATES _rkg_only)
  set(RKG_ONLY ${_rkg_only})
  message(STATUS "rkg: partial build of ${RKG_ONLY}")
endif()

# Modules in dependency order; a module folder joins the build once it has a CMakeLists.txt.
foreach(module storage query drivers executor server)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt AND
     (NOT RKG_ONLY OR module IN_LIST RKG_ONLY))
    add_subdirectory(${module})
  endif()
endforeach()

if(RKG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
