# SPDX-License-Identifier: MIT
# rkg_drivers_mujoco: the Kinova Gen3 workcell on MuJoCo (physics, contact grasping) with an
# eye-in-hand colour + depth camera rendered offscreen through EGL (no display needed).
if(NOT MUJOCO_INCLUDE_DIR OR NOT MUJOCO_LIBRARY)
  message(FATAL_ERROR "RKG_WITH_MUJOCO is on but mujoco/mujoco.h or libmujoco was not found "
                      "(Debian: apt-get install libmujoco-dev)")
endif()
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(nlohmann_json 3.2 REQUIRED)

add_library(rkg_drivers_mujoco
  model.cpp
  mujoco_world.cpp
  mujoco_arm.cpp
  mujoco_camera.cpp
  mujoco_workcell.cpp
  detail/egl_context.cpp
)
target_link_libraries(rkg_drivers_mujoco
  PUBLIC rkg_drivers
  PRIVATE ${MUJOCO_LIBRARY} OpenGL::EGL nlohmann_json::nlohmann_json)
target_include_directories(rkg_drivers_mujoco SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
