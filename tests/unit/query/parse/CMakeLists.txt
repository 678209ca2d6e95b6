# SPDX-License-Identifier: MIT
add_executable(rkg_query_parse_tests lexer_test.cpp parser_test.cpp update_test.cpp)
target_link_libraries(rkg_query_parse_tests PRIVATE rkg_query_parse GTest::gtest_main)
gtest_discover_tests(rkg_query_parse_tests TEST_PREFIX "query.parse.")

# libFuzzer target (clang only): configure with -DCMAKE_C_COMPILER=clang
# -DCMAKE_CXX_COMPILER=clang++ -DRKG_SANITIZE=address,undefined,fuzzer-no-link -DRKG_FUZZ=ON
# (fuzzer-no-link instruments the parser libraries), then run
# rkg_query_parse_fuzz CORPUS_DIR -max_total_time=600, seeding CORPUS_DIR with W3C .rq/.ru files.
option(RKG_FUZZ "Build libFuzzer targets (needs clang)" OFF)
if(RKG_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_executable(rkg_query_parse_fuzz parse_fuzz.cpp)
  target_link_libraries(rkg_query_parse_fuzz PRIVATE rkg_query_algebra)
  target_compile_options(rkg_query_parse_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(rkg_query_parse_fuzz PRIVATE -fsanitize=fuzzer)
endif()
