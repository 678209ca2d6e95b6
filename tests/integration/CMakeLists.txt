# SPDX-License-Identifier: MIT
# End-to-end tests of the binaries: they run the real `rkg` and `rkgd` on data from the
# repository's own history generator (tests/data/gen_history.py).
set(env "RKG=$<TARGET_FILE:rkg>;RKGD=$<TARGET_FILE:rkgd>;RKG_GEN_HISTORY=${CMAKE_SOURCE_DIR}/tests/data/gen_history.py")
foreach(t cli_roundtrip cli_crash cli_simulate rkgd_smoke service_syscalls)
  add_test(NAME integration.${t} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${t}.sh)
  set_tests_properties(integration.${t} PROPERTIES ENVIRONMENT "${env}" TIMEOUT 600
                                                   SKIP_RETURN_CODE 77)
endforeach()

# Crash safety (issue 20): rkgd killed with SIGKILL during acknowledged writes while readers
# query, RKG_CRASH_CYCLES times (default 12, ~30 s); uses http/rkgd_harness.py.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME integration.crash_safety
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/crash_safety/crash_safety_test.py)
set_tests_properties(integration.crash_safety PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300)

# HTTP protocol tests against a started rkgd.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/http/CMakeLists.txt)
  add_subdirectory(http)
endif()

# Robot tasks end to end (executor + simulator + store), when that folder exists.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/robot/CMakeLists.txt)
  add_subdirectory(robot)
endif()

# Fleet replication and federation (issue 16).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fleet/CMakeLists.txt)
  add_subdirectory(fleet)
endif()

# The web console in headless Chromium, when that folder exists.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/console/CMakeLists.txt)
  add_subdirectory(console)
endif()
