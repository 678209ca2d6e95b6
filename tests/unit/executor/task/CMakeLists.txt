# SPDX-License-Identifier: MIT
# Unit tests of executor/task: task graphs <-> RDF, hand-written graphs, JSON submissions.
if(TARGET rkg_task)
  add_executable(rkg_task_tests task_graph_test.cpp)
  target_link_libraries(rkg_task_tests PRIVATE rkg_task GTest::gtest_main)
  gtest_discover_tests(rkg_task_tests)
endif()
