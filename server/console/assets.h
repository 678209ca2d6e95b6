// SPDX-License-Identifier: MIT
// The web console's files as rkgd serves them: built by server/console/build.mjs, gzipped,
// compiled into the binary (no other server, no CDN).
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

namespace rkg::server::console {

/// One file of the console, served at `path` (e.g. "/ui/assets/query.js").
struct Asset {
  std::string_view path;
  std::string_view contentType;
  std::span<const unsigned char> gzip;  ///< the file, gzipped
  std::size_t size;                     ///< its size before gzip
  std::string_view etag;                ///< quoted, from the file's hash
};

/// Every asset, sorted by path; empty when rkgd was built with RKG_WITH_CONSOLE=OFF.
std::span<const Asset> assets();

}  // namespace rkg::server::console
