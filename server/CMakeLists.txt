# SPDX-License-Identifier: MIT
# The rkgd server and the rkg command-line tool. With the executor (every build but one whose
# RKG_ONLY leaves it out, e.g. -DRKG_ONLY="storage;query;server"), rkgd also runs tasks and the
# robot and rkg simulates and specifies; without, they serve and query the store only.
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
  detail/connection_hub.cpp
  detail/query_scheduler.cpp
  error_mapping.cpp
  negotiation.cpp
  reply.cpp
  thread_policy.cpp
  lifecycle.cpp
  admin_routes.cpp
  upstream/update_text.cpp
  upstream/shipper.cpp
  upstream/replication.cpp
  service_client.cpp
)
target_link_libraries(rkg_server
  PUBLIC rkg_storage rkg_query_parse rkg_query_update rkg_query_results rkg_query
  PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json OpenSSL::Crypto)
if(TARGET rkg_executor)
  # The /tasks routes and the executor's errors (RKG_WITH_EXECUTOR in the sources).
  target_sources(rkg_server PRIVATE task_routes.cpp)
  target_link_libraries(rkg_server PUBLIC rkg_executor)
  target_compile_definitions(rkg_server PUBLIC RKG_WITH_EXECUTOR=1)
endif()
add_subdirectory(console)  # the web console: its assets and routes (server/console_routes.cpp)

add_executable(rkg rkg_cli.cpp upstream/outbox_cli.cpp lifecycle.cpp)
target_link_libraries(rkg PRIVATE rkg_storage rkg_query)

add_executable(rkgd rkgd_main.cpp)
target_link_libraries(rkgd PRIVATE rkg_server PkgConfig::SYSTEMD)
if(TARGET rkg_specify)
  target_link_libraries(rkg PRIVATE rkg_control rkg_specify)
  target_compile_definitions(rkg PRIVATE RKG_WITH_EXECUTOR=1)
  target_link_libraries(rkgd PRIVATE rkg_specify)
endif()
# The schema files rkgd loads into the ontology graph unless --ontology-dir says otherwise.
target_compile_definitions(rkgd PRIVATE RKG_ONTOLOGY_DIR="${PROJECT_SOURCE_DIR}/ontology")

# The simulated (or real) robot behind the executor's action nodes.
if(TARGET rkg_robot)
  target_link_libraries(rkg PRIVATE rkg_robot rkg_executor)
  target_link_libraries(rkgd PRIVATE rkg_robot nlohmann_json::nlohmann_json)
  target_sources(rkgd PRIVATE robot_routes.cpp)  # the /robot routes, over the RobotSession
endif()
