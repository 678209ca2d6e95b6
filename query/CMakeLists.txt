# SPDX-License-Identifier: MIT
# SPARQL stages in pipeline order; each stage links only the stages before it.
foreach(stage parse algebra expr results opt eval update)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
