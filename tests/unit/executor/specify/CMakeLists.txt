# SPDX-License-Identifier: MIT
# Unit tests of executor/specify: knowledge base files, look-ups, canonicalization, images.
if(TARGET rkg_specify)
  add_executable(rkg_specify_tests specify_test.cpp)
  target_link_libraries(rkg_specify_tests PRIVATE rkg_specify GTest::gtest_main)
  gtest_discover_tests(rkg_specify_tests)
endif()
