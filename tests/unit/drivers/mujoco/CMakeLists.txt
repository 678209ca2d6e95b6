# SPDX-License-Identifier: MIT
# MuJoCo driver tests: the model's kinematics against the DH reference, contact grasping, the
# RobotDriver commands, and the headless camera's projection and depth.
add_executable(rkg_drivers_mujoco_tests
  arm_test.cpp
  camera_test.cpp
  concurrency_test.cpp
  model_test.cpp
  workcell_test.cpp
)
target_link_libraries(rkg_drivers_mujoco_tests PRIVATE rkg_drivers_mujoco ${MUJOCO_LIBRARY}
                      GTest::gtest_main)
target_include_directories(rkg_drivers_mujoco_tests SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_compile_definitions(rkg_drivers_mujoco_tests PRIVATE RKG_SCENES_DIR="${RKG_SCENES_DIR}")
gtest_discover_tests(rkg_drivers_mujoco_tests DISCOVERY_TIMEOUT 60)

# Seeded colours rendered by MuJoCo and found by perception from their colour names (needs the
# executor's perception library: not in an RKG_ONLY build without it).
if(TARGET rkg_perception)
  add_executable(rkg_mujoco_perception_tests colour_test.cpp)
  target_link_libraries(rkg_mujoco_perception_tests PRIVATE rkg_drivers_mujoco rkg_perception
                        ${MUJOCO_LIBRARY} GTest::gtest_main)
  target_include_directories(rkg_mujoco_perception_tests SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
  target_compile_definitions(rkg_mujoco_perception_tests PRIVATE
                             RKG_SCENES_DIR="${RKG_SCENES_DIR}")
  gtest_discover_tests(rkg_mujoco_perception_tests DISCOVERY_TIMEOUT 60)
endif()

# Each public header compiles on its own.
set(rkg_mujoco_headers
  drivers/mujoco/model.h drivers/mujoco/mujoco_arm.h drivers/mujoco/mujoco_camera.h
  drivers/mujoco/mujoco_world.h drivers/mujoco/mujoco_workcell.h)
set(rkg_mujoco_header_sources "")
foreach(h ${rkg_mujoco_headers})
  string(MAKE_C_IDENTIFIER ${h} id)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp)
  file(CONFIGURE OUTPUT ${src} CONTENT "#include \"${h}\"\n")
  list(APPEND rkg_mujoco_header_sources ${src})
endforeach()
add_library(rkg_mujoco_header_check OBJECT ${rkg_mujoco_header_sources})
target_link_libraries(rkg_mujoco_header_check PRIVATE rkg_drivers_mujoco)
add_dependencies(rkg_drivers_mujoco_tests rkg_mujoco_header_check)
