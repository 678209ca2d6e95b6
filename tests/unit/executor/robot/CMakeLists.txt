# SPDX-License-Identifier: MIT
# Robot action nodes over the simulated workcell, and scenarios run as executor tasks.
if(TARGET rkg_robot)
  add_executable(rkg_robot_tests robot_actions_test.cpp scenario_task_test.cpp submit_specify_test.cpp)
  target_link_libraries(rkg_robot_tests PRIVATE rkg_robot GTest::gtest_main)
  target_compile_definitions(rkg_robot_tests PRIVATE
    RKG_SCENES_DIR="${RKG_SCENES_DIR}" RKG_SCENARIOS_DIR="${RKG_SCENARIOS_DIR}")
  gtest_discover_tests(rkg_robot_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
endif()
