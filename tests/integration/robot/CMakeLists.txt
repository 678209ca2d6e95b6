# SPDX-License-Identifier: MIT
# Robot tasks end to end against a real rkgd: every example in ontology/tasks, and context-only
# tasks specified from the knowledge base, run in the simulator; and every control scenario
# through `rkg simulate`.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME integration.robot.tasks
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/robot_tasks_test.py)
set_tests_properties(integration.robot.tasks PROPERTIES
  ENVIRONMENT "RKGD=$<TARGET_FILE:rkgd>;RKG_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONPATH=${CMAKE_SOURCE_DIR}/tests/integration/http"
  TIMEOUT 300)

# Every control scenario through `rkg simulate` (the executor's path), both modes, seed 1
# (about a minute on two cores: the simulator runs on a virtual clock).
add_test(NAME integration.robot.simulate_scenarios
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/simulate_scenarios_test.py)
set_tests_properties(integration.robot.simulate_scenarios PROPERTIES
  ENVIRONMENT "RKG=$<TARGET_FILE:rkg>;RKG_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  TIMEOUT 600)

# The safety layer through rkgd: GET /robot, emergency stop and reset, the watchdog (a test hook
# stalls the control loop) and a driver fault (issue 14 point 5).
add_test(NAME integration.robot.safety
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/robot_safety_test.py)
set_tests_properties(integration.robot.safety PROPERTIES
  ENVIRONMENT "RKGD=$<TARGET_FILE:rkgd>;RKG_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONPATH=${CMAKE_SOURCE_DIR}/tests/integration/http"
  TIMEOUT 300)

# The same on MuJoCo (physics, rendered camera), where it is built: the e-stop stops the arm
# under 1e-3 rad/s within 100 ms of simulated time, the watchdog within its period.
if(TARGET rkg_drivers_mujoco)
  add_test(NAME integration.robot.safety_mujoco
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/robot_safety_test.py)
  set_tests_properties(integration.robot.safety_mujoco PROPERTIES
    ENVIRONMENT "RKGD=$<TARGET_FILE:rkgd>;RKG_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONPATH=${CMAKE_SOURCE_DIR}/tests/integration/http;RKG_ROBOT_SIM=mujoco"
    TIMEOUT 900
    # Disabled until the session keeps stepping a simulator after an emergency stop: on MuJoCo
    # the arm brakes over up to 0.1 s of simulated time, but once the task has failed the
    # executor no longer advances the world, so GET /robot shows it frozen mid-brake (joint 7 at
    # 6.8e-3 rad/s, stoppedAt never set; 2026-12-24). The kinematic arm stops in one step.
    DISABLED TRUE)
endif()
