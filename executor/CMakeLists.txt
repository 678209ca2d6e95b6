# SPDX-License-Identifier: MIT
# Executor parts: behaviour trees, perception, visual-servoing control, task graphs, then the
# executor itself (pull -> specify -> tick -> conceptualize -> abstract -> union).
foreach(part bt perception control task specify)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

if(TARGET rkg_task AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/executor.cpp)
  find_package(nlohmann_json REQUIRED)
  add_library(rkg_executor
    abstraction.cpp
    conceptualizer.cpp
    executor.cpp
    ontology.cpp
    task_service.cpp
    detail/store_event_writer.cpp
  )
  target_link_libraries(rkg_executor PUBLIC rkg_task rkg_bt rkg_storage Threads::Threads
                        PRIVATE nlohmann_json::nlohmann_json)
endif()

# Robot actions as behaviour-tree nodes (control layer + simulator behind the executor).
if(TARGET rkg_executor AND TARGET rkg_control AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/robot/CMakeLists.txt)
  add_subdirectory(robot)
endif()
