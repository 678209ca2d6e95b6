# SPDX-License-Identifier: MIT
# rkg_task: task graphs as RDF (to and from bt::NodeSpec) and JSON task submissions.
find_package(nlohmann_json REQUIRED)
add_library(rkg_task
  json_task.cpp
  task_graph.cpp
  triples.cpp
)
target_link_libraries(rkg_task PUBLIC rkg_bt rkg_storage PRIVATE nlohmann_json::nlohmann_json)
