# SPDX-License-Identifier: MIT
# Benchmarks (never timed assertions). Shell benchmarks run with `bash tests/bench/run.sh`.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bt/CMakeLists.txt AND TARGET rkg_bt)
  add_subdirectory(bt)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/specify/CMakeLists.txt AND TARGET rkg_specify)
  add_subdirectory(specify)
endif()
# Further benchmark folders join when they have a CMakeLists.txt (each checks its own targets).
foreach(part control query server executor mujoco storage)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
