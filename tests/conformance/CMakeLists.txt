# SPDX-License-Identifier: MIT
# W3C conformance runners: rdf/ for the RDF 1.1 syntaxes, sparql/ for SPARQL 1.1.
add_subdirectory(rdf)
# The SPARQL runner needs the query engine (absent from partial builds with RKG_ONLY).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sparql/CMakeLists.txt AND TARGET rkg_query_algebra)
  add_subdirectory(sparql)
endif()
