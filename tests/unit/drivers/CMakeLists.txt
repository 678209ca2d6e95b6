# SPDX-License-Identifier: MIT
# Driver tests: kinematics against Kinova's figures, the simulator's arm, gripper, scene, camera.
add_executable(rkg_drivers_tests
  clock_test.cpp
  gen3_kinematics_test.cpp
  scene_test.cpp
  sim_arm_test.cpp
  sim_camera_test.cpp
)
target_link_libraries(rkg_drivers_tests PRIVATE rkg_drivers GTest::gtest_main)
target_compile_definitions(rkg_drivers_tests PRIVATE RKG_SCENES_DIR="${RKG_SCENES_DIR}")
gtest_discover_tests(rkg_drivers_tests DISCOVERY_TIMEOUT 60)
