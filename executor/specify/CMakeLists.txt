# SPDX-License-Identifier: MIT
# rkg_specify: task specification from the knowledge base (symbolic, canonical, image, combined).
if(TARGET rkg_query AND TARGET rkg_storage AND TARGET rkg_task)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc features2d imgcodecs)
  find_package(nlohmann_json REQUIRED)
  add_library(rkg_specify
    cli.cpp
    context_parser.cpp
    hook.cpp
    image_descriptor.cpp
    specifier.cpp
    taxonomy.cpp
    wordnet.cpp
  )
  target_link_libraries(rkg_specify
    PUBLIC rkg_query rkg_storage rkg_task ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
  target_include_directories(rkg_specify SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
  if(TARGET rkg_drivers)
    target_link_libraries(rkg_specify PRIVATE rkg_drivers)
    target_compile_definitions(rkg_specify PUBLIC RKG_SPECIFY_WITH_SIM=1)
  endif()
  if(RKG_SCENES_DIR)
    set(RKG_SPECIFY_SCENES "${RKG_SCENES_DIR}")
  else()
    set(RKG_SPECIFY_SCENES "${PROJECT_SOURCE_DIR}/drivers/scenes")
  endif()
  target_compile_definitions(rkg_specify PUBLIC
    RKG_SPECIFY_SCENES_DIR="${RKG_SPECIFY_SCENES}"
    RKG_SPECIFY_KB_DIR="${PROJECT_SOURCE_DIR}/ontology/kb")

  # The executable is `rkg_specify` (executables use underscores); its target needs another
  # name because the library is the target `rkg_specify`.
  add_executable(rkg_specify_tool rkg_specify_main.cpp)
  target_link_libraries(rkg_specify_tool PRIVATE rkg_specify)
  set_target_properties(rkg_specify_tool PROPERTIES OUTPUT_NAME rkg_specify)
endif()
