# SPDX-License-Identifier: MIT
# Executor parts: behaviour trees, perception, visual-servoing control, then the executor itself.
foreach(part bt perception control)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
