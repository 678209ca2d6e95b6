# SPDX-License-Identifier: MIT
# rkg_mujoco_bench: physics plus rendering of one 15 Hz control period on the MuJoCo workcell.
if(TARGET rkg_drivers_mujoco)
  add_executable(rkg_mujoco_bench mujoco_bench.cpp)
  target_link_libraries(rkg_mujoco_bench PRIVATE rkg_drivers_mujoco)
  target_compile_definitions(rkg_mujoco_bench PRIVATE RKG_SCENES_DIR="${RKG_SCENES_DIR}")
endif()
