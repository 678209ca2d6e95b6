# SPDX-License-Identifier: MIT
# libFuzzer targets, built with -DRKG_FUZZ=ON (clang; tests/fuzz/run.sh does it): one executable
# rkg_<name>_fuzz per <name>_fuzz.cpp, seed corpus in corpus/<name>/. The libraries are compiled
# with -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt); only the targets
# link the fuzzer's main.

# rkg_fuzz_target(<name> LIBS lib...): rkg_<name>_fuzz from <name>_fuzz.cpp, linked to the
# libraries the input path needs (nothing happens while the file does not exist yet).
function(rkg_fuzz_target name)
  cmake_parse_arguments(arg "" "" "LIBS" ${ARGN})
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cpp)
  if(NOT EXISTS ${src} OR TARGET rkg_${name}_fuzz)
    return()
  endif()
  add_executable(rkg_${name}_fuzz ${src})
  target_link_libraries(rkg_${name}_fuzz PRIVATE ${arg_LIBS})
  target_link_options(rkg_${name}_fuzz PRIVATE -fsanitize=fuzzer)
  add_dependencies(rkg_fuzz rkg_${name}_fuzz)
endfunction()

# `cmake --build <dir> --target rkg_fuzz` builds every target.
add_custom_target(rkg_fuzz)

# One line per target, naming what it links (a target without a line links the whole stack).
rkg_fuzz_target(turtle LIBS rkg_storage)
rkg_fuzz_target(sparql LIBS rkg_query rkg_query_update)
rkg_fuzz_target(task_json LIBS rkg_task)
rkg_fuzz_target(http LIBS rkg_server)

# Every other *_fuzz.cpp present: linked to rkg_server, which brings every library.
file(GLOB fuzz_sources RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(src ${fuzz_sources})
  string(REGEX REPLACE "_fuzz\\.cpp$" "" name ${src})
  rkg_fuzz_target(${name} LIBS rkg_server)
endforeach()
