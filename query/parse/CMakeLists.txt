# SPDX-License-Identifier: MIT
# rkg_query_parse: SPARQL 1.1 Query/Update lexer, recursive-descent parser and AST. It reads
# the names and argument counts of functions from rkg_query_expr's tables.
add_library(rkg_query_parse
  detail/lexer.cpp
  parser.cpp
)
target_link_libraries(rkg_query_parse PUBLIC rkg_storage PRIVATE rkg_query_expr)
