# SPDX-License-Identifier: MIT
# The web console: `npm ci` from the lock file into the build tree, an esbuild bundle, and the
# gzipped assets compiled into rkgd as rkg_console_assets. npm runs again only when the lock
# file, package.json, build.mjs or a source under src/ changes.
option(RKG_WITH_CONSOLE "Build the web console into rkgd (needs node and npm)" ON)

# The routes (server/console_routes.cpp) are part of rkg_server whether or not the assets are
# built; without them every console page answers 404 naming RKG_WITH_CONSOLE.
find_package(ZLIB REQUIRED)
target_sources(rkg_server PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../console_routes.cpp)
target_link_libraries(rkg_server PRIVATE rkg_console_assets ZLIB::ZLIB)

if(NOT RKG_WITH_CONSOLE)
  add_library(rkg_console_assets STATIC no_assets.cpp)
  return()
endif()

# Debian's /usr/bin first, then whatever PATH has (a node in /usr/local, nvm, pyenv-like).
find_program(RKG_NODE NAMES node nodejs HINTS /usr/bin /usr/local/bin)
find_program(RKG_NPM NAMES npm HINTS /usr/bin /usr/local/bin)
if(NOT RKG_NODE OR NOT RKG_NPM)
  message(FATAL_ERROR
    "RKG_WITH_CONSOLE is ON but node or npm was not found (node: ${RKG_NODE}, npm: ${RKG_NPM}). "
    "Install Debian's nodejs and npm (deploy/packages.txt; bash deploy/install-deps.sh), point "
    "-DRKG_NODE=/path/to/node -DRKG_NPM=/path/to/npm at them, or configure with "
    "-DRKG_WITH_CONSOLE=OFF for an rkgd without the console.")
endif()
execute_process(COMMAND ${RKG_NODE} -e "process.stdout.write(process.versions.node)"
                OUTPUT_VARIABLE node_version RESULT_VARIABLE node_rc)
if(NOT node_rc EQUAL 0 OR node_version VERSION_LESS 18)
  message(FATAL_ERROR "RKG_WITH_CONSOLE needs node 18 or later; ${RKG_NODE} is '${node_version}'")
endif()
# npm runs on the node found above (its script names `node` through PATH, which may be another).
get_filename_component(npm_real ${RKG_NPM} REALPATH)
if(npm_real MATCHES "\\.js$")
  set(npm_command ${RKG_NODE} ${npm_real})
else()
  set(npm_command ${RKG_NPM})
endif()
message(STATUS "console: node ${node_version} (${RKG_NODE}), npm ${npm_real}")

set(npm_dir ${CMAKE_CURRENT_BINARY_DIR}/npm)
set(npm_stamp ${npm_dir}/node_modules/.rkg-npm-ci)
# npm ci in a copy of the manifest: node_modules stays out of the source tree.
# --ignore-scripts: no package needs its install script here (esbuild's binary is its
# optional dependency @esbuild/linux-x64).
add_custom_command(
  OUTPUT ${npm_stamp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${npm_dir}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${npm_dir}
  COMMAND ${CMAKE_COMMAND} -E chdir ${npm_dir}
          ${npm_command} ci --ignore-scripts --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${npm_stamp}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "console: npm ci"
  VERBATIM)

file(GLOB_RECURSE console_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
set(assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/console_assets.cpp)
add_custom_command(
  OUTPUT ${assets_cpp}
  COMMAND ${RKG_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs --node-modules ${npm_dir}/node_modules
          --out ${CMAKE_CURRENT_BINARY_DIR}/dist --cpp ${assets_cpp}
  DEPENDS ${npm_stamp} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${console_sources}
  COMMENT "console: bundle and embed the assets"
  VERBATIM)

add_library(rkg_console_assets STATIC ${assets_cpp})
