# SPDX-License-Identifier: MIT
# Benchmarks (never timed assertions). Shell benchmarks run with `bash tests/bench/run.sh`.
foreach(dir bt)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
