# SPDX-License-Identifier: MIT
# Unit tests of executor/specify: knowledge base files, look-ups, canonicalization, images.
if(TARGET rkg_specify)
  add_executable(rkg_specify_tests specify_test.cpp)
  target_link_libraries(rkg_specify_tests PRIVATE rkg_specify GTest::gtest_main)
  gtest_discover_tests(rkg_specify_tests)
endif()
if(TARGET rkg_specify AND TARGET rkg_executor)
  # The adapter's hook type is the executor's: checked at compile time.
  target_link_libraries(rkg_specify_tests PRIVATE rkg_executor)
  target_compile_definitions(rkg_specify_tests PRIVATE RKG_SPECIFY_TEST_EXECUTOR=1)
endif()
if(TARGET rkg_specify)
  # WordNet's nouns (wordnet-base) and the climb; the suite skips what needs the database
  # when /usr/share/wordnet (or RKG_WORDNET_DIR) has none.
  add_executable(rkg_wordnet_tests wordnet_test.cpp)
  target_link_libraries(rkg_wordnet_tests PRIVATE rkg_specify GTest::gtest_main)
  gtest_discover_tests(rkg_wordnet_tests)
endif()
if(TARGET rkg_specify AND TARGET rkg_robot)
  # Algorithm 1's loop: a task run in the kinematic simulator, then specified from.
  add_executable(rkg_specify_loop_tests loop_test.cpp)
  target_link_libraries(rkg_specify_loop_tests PRIVATE rkg_specify rkg_robot GTest::gtest_main)
  gtest_discover_tests(rkg_specify_loop_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
