# SPDX-License-Identifier: MIT
# SPARQL stages in pipeline order; each stage links only the stages before it. expr (values,
# operators, functions) comes first: the parser reads its table of functions.
foreach(stage expr parse algebra results opt eval update)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()

# rkg_query: the engine (parse -> algebra -> optimize -> plan -> evaluate -> results sink).
if(TARGET rkg_query_eval AND TARGET rkg_query_results)
  add_library(rkg_query engine.cpp)
  target_link_libraries(rkg_query PUBLIC rkg_query_eval rkg_query_results rkg_query_parse)
endif()
