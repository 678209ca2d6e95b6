# SPDX-License-Identifier: MIT
# Unit tests of the executor: routing events in the store, one transaction per tick,
# abstraction and knowledge-base union, cancellation, the task service.
if(TARGET rkg_executor)
  add_executable(rkg_executor_tests
    abstraction_test.cpp
    routing_test.cpp
    service_test.cpp
    throughput_test.cpp
  )
  target_link_libraries(rkg_executor_tests PRIVATE rkg_executor GTest::gtest_main)
  gtest_discover_tests(rkg_executor_tests)
endif()
