# SPDX-License-Identifier: MIT
# Perception tests on frames rendered by the simulator with known geometry.
add_executable(rkg_perception_tests perception_test.cpp independence_test.cpp)
target_link_libraries(rkg_perception_tests PRIVATE rkg_perception rkg_drivers GTest::gtest_main)
target_compile_definitions(rkg_perception_tests PRIVATE RKG_SCENES_DIR="${RKG_SCENES_DIR}"
                                                   RKG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(rkg_perception_tests DISCOVERY_TIMEOUT 60)
