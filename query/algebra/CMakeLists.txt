# SPDX-License-Identifier: MIT
# rkg_query_algebra: the SPARQL 1.1 algebra (§18), AST translation and SSE printing.
add_library(rkg_query_algebra
  sse.cpp
  translate.cpp
)
target_link_libraries(rkg_query_algebra PUBLIC rkg_query_parse)
