# SPDX-License-Identifier: MIT
# Control tests: error functions, Broyden, the controller in the simulator, scenario runs.
add_executable(rkg_control_tests
  constraints_test.cpp
  broyden_jacobian_test.cpp
  uibvs_controller_test.cpp
  approach_test.cpp
  scenario_test.cpp
)
target_link_libraries(rkg_control_tests PRIVATE rkg_control GTest::gtest_main)
target_compile_definitions(rkg_control_tests PRIVATE
  RKG_SCENES_DIR="${RKG_SCENES_DIR}" RKG_SCENARIOS_DIR="${RKG_SCENARIOS_DIR}")
gtest_discover_tests(rkg_control_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
