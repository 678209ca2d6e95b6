# SPDX-License-Identifier: MIT
# rkg_kortex: the real Kinova Gen3 through Kinova's Kortex C++ API (not packaged in Debian).
# Built only with -DRKG_WITH_KORTEX=ON and when the SDK is found under KORTEX_ROOT.
set(KORTEX_ROOT "$ENV{KORTEX_ROOT}" CACHE PATH "Kortex API SDK root (include/, lib/)")
find_path(KORTEX_INCLUDE_DIR BaseClientRpc.h
  HINTS ${KORTEX_ROOT}/include/client ${KORTEX_ROOT}/include)
find_library(KORTEX_LIBRARY NAMES KortexApiCpp
  HINTS ${KORTEX_ROOT}/lib/release ${KORTEX_ROOT}/lib)
if(NOT KORTEX_INCLUDE_DIR OR NOT KORTEX_LIBRARY)
  # Asked for explicitly, so a missing SDK is an error, not a build without the driver.
  message(FATAL_ERROR
    "RKG_WITH_KORTEX is ON but the Kortex API C++ SDK was not found under "
    "KORTEX_ROOT='${KORTEX_ROOT}' (looked for include/client/BaseClientRpc.h and "
    "lib/release/libKortexApiCpp.a). Kinova distributes it (kortex_api-2.x.y, Linux x86_64 GCC); "
    "unpack it and configure with -DKORTEX_ROOT=<dir>, or turn RKG_WITH_KORTEX off. "
    "See drivers/kortex/README.md.")
endif()
get_filename_component(KORTEX_INCLUDE_ROOT ${KORTEX_INCLUDE_DIR} DIRECTORY)
add_library(rkg_kortex kortex_driver.cpp)
target_include_directories(rkg_kortex SYSTEM PRIVATE
  ${KORTEX_INCLUDE_DIR}
  ${KORTEX_INCLUDE_ROOT}/common
  ${KORTEX_INCLUDE_ROOT}/messages
  ${KORTEX_INCLUDE_ROOT}/client_stubs
  ${KORTEX_INCLUDE_ROOT}/google
  ${KORTEX_INCLUDE_ROOT})
target_compile_definitions(rkg_kortex PRIVATE _OS_UNIX)
target_link_libraries(rkg_kortex PUBLIC rkg_drivers PRIVATE ${KORTEX_LIBRARY} Threads::Threads)
