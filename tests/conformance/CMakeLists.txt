# SPDX-License-Identifier: MIT
# W3C conformance runners: rdf/ for the RDF 1.1 syntaxes, sparql/ for SPARQL 1.1 syntax tests
# (and the shared manifest reader), sparql_eval/ for SPARQL 1.1 evaluation tests,
# sparql_update/ for SPARQL 1.1 Update tests.
add_subdirectory(rdf)
# The SPARQL runners need the query engine (absent from partial builds with RKG_ONLY).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sparql/CMakeLists.txt AND TARGET rkg_query_algebra)
  add_subdirectory(sparql)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sparql_eval/CMakeLists.txt AND TARGET rkg_query)
    add_subdirectory(sparql_eval)
  endif()
  if(TARGET rkg_query_update)
    add_subdirectory(sparql_update)
  endif()
endif()
