# SPDX-License-Identifier: MIT
# Robot tasks end to end against a real rkgd: every example in ontology/tasks, and context-only
# tasks specified from the knowledge base, run in the simulator.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME integration.robot.tasks
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/robot_tasks_test.py)
set_tests_properties(integration.robot.tasks PROPERTIES
  ENVIRONMENT "RKGD=$<TARGET_FILE:rkgd>;RKG_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONPATH=${CMAKE_SOURCE_DIR}/tests/integration/http"
  TIMEOUT 300)
