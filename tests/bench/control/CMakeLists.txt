# SPDX-License-Identifier: MIT
# rkg_control_bench: the paper's Tables II and III in simulation and the control-step cost.
if(TARGET rkg_control)
  add_executable(rkg_control_bench control_bench.cpp)
  target_link_libraries(rkg_control_bench PRIVATE rkg_control)
  target_compile_definitions(rkg_control_bench PRIVATE RKG_SCENARIOS_DIR="${RKG_SCENARIOS_DIR}")
endif()
