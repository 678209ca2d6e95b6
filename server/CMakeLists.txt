# SPDX-License-Identifier: MIT
# The rkgd server and the rkg command-line tool.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json REQUIRED)

add_executable(rkg rkg_cli.cpp)
target_link_libraries(rkg PRIVATE rkg_storage)

add_executable(rkgd rkgd_main.cpp)
target_link_libraries(rkgd PRIVATE rkg_storage PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
