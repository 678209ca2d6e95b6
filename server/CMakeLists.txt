# SPDX-License-Identifier: MIT
# The rkgd server and the rkg command-line tool.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
find_package(nlohmann_json REQUIRED)
find_package(OpenSSL REQUIRED)  # SHA-256 of bearer tokens, compared in constant time

# rkg_server: protocol parsing, configuration, the writer queue and the routes, without main()
# so that unit tests link it.
add_library(rkg_server
  config.cpp
  log.cpp
  metrics.cpp
  protocol.cpp
  endpoint.cpp
  engine_query_service.cpp
  http_server.cpp
  task_routes.cpp
  detail/connection_hub.cpp
  detail/query_scheduler.cpp
  error_mapping.cpp
  negotiation.cpp
  reply.cpp
  thread_policy.cpp
)
target_link_libraries(rkg_server
  PUBLIC rkg_storage rkg_query_parse rkg_query_update rkg_query_results rkg_query rkg_executor
  PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json OpenSSL::Crypto)
add_subdirectory(console)  # the web console: its assets and routes (server/console_routes.cpp)

add_executable(rkg rkg_cli.cpp)
target_link_libraries(rkg PRIVATE rkg_storage rkg_query rkg_control rkg_specify)

add_executable(rkgd rkgd_main.cpp)
target_link_libraries(rkgd PRIVATE rkg_server rkg_specify PkgConfig::SYSTEMD)
# The schema files rkgd loads into the ontology graph unless --ontology-dir says otherwise.
target_compile_definitions(rkgd PRIVATE RKG_ONTOLOGY_DIR="${PROJECT_SOURCE_DIR}/ontology")

# The simulated (or real) robot behind the executor's action nodes.
if(TARGET rkg_robot)
  target_link_libraries(rkg PRIVATE rkg_robot rkg_executor)
  target_link_libraries(rkgd PRIVATE rkg_robot nlohmann_json::nlohmann_json)
  target_sources(rkgd PRIVATE robot_routes.cpp)  # the /robot routes, over the RobotSession
endif()
