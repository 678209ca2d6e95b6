# SPDX-License-Identifier: MIT
# HTTP load client for rkgd and peer endpoints (bash tests/bench/server/http_bench.sh runs it).
pkg_check_modules(RKG_BENCH_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json REQUIRED)
add_executable(rkg_http_load http_load.cpp)
target_link_libraries(rkg_http_load PRIVATE PkgConfig::RKG_BENCH_HTTPLIB nlohmann_json::nlohmann_json
                      Threads::Threads)
