# SPDX-License-Identifier: MIT
# MuJoCo driver tests: the model's kinematics against the DH reference, contact grasping, the
# RobotDriver commands, and the headless camera's projection and depth.
add_executable(rkg_drivers_mujoco_tests
  arm_test.cpp
  camera_test.cpp
  model_test.cpp
  workcell_test.cpp
)
target_link_libraries(rkg_drivers_mujoco_tests PRIVATE rkg_drivers_mujoco ${MUJOCO_LIBRARY}
                      GTest::gtest_main)
target_include_directories(rkg_drivers_mujoco_tests SYSTEM PRIVATE ${MUJOCO_INCLUDE_DIR})
target_compile_definitions(rkg_drivers_mujoco_tests PRIVATE RKG_SCENES_DIR="${RKG_SCENES_DIR}")
gtest_discover_tests(rkg_drivers_mujoco_tests DISCOVERY_TIMEOUT 60)
