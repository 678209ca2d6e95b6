# SPDX-License-Identifier: MIT
# W3C conformance runners: rdf/ for the RDF 1.1 syntaxes, sparql/ for SPARQL 1.1.
foreach(suite rdf sparql)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
