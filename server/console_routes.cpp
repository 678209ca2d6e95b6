// SPDX-License-Identifier: MIT
// Console routes: a request path to one of the embedded assets, with the console's headers.
#include "server/console_routes.h"

#include <zlib.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "server/console/assets.h"

namespace rkg::server {

namespace {

/// The asset a path names: the pages by their routes, the rest under /ui/ as built.
std::string assetPath(std::string_view path) {
  if (path == "/" || path == "/ui" || path == "/ui/") return "/ui/index.html";
  if (path == "/ui/tasks" || path == "/ui/tasks/") return "/ui/tasks.html";
  if (path.starts_with("/ui/tasks/") && path.find('/', 10) == std::string_view::npos)
    return "/ui/task.html";
  if (path == "/ui/kb" || path == "/ui/kb/") return "/ui/kb.html";
  if (path.starts_with("/ui/assets/")) return std::string(path);
  return {};
}

const console::Asset* findAsset(std::string_view path) {
  auto all = console::assets();
  auto it =
      std::lower_bound(all.begin(), all.end(), path,
                       [](const console::Asset& a, std::string_view p) { return a.path < p; });
  return it != all.end() && it->path == path ? &*it : nullptr;
}

/// True when an Accept-Encoding value allows gzip: it names gzip (not with q=0) or "*".
bool acceptsGzip(std::string_view acceptEncoding) {
  const std::size_t at = acceptEncoding.find("gzip");
  if (at == std::string_view::npos) return acceptEncoding.find('*') != std::string_view::npos;
  std::string params;  // what follows "gzip" up to the next coding, without spaces
  for (char c : acceptEncoding.substr(at + 4)) {
    if (c == ',') break;
    if (c != ' ') params += c;
  }
  const bool refused =
      params.starts_with(";q=0") && params.find_first_of("123456789", 4) == std::string::npos;
  return !refused;
}

/// The asset as it was before gzip, for a client that does not accept gzip.
std::string gunzip(const console::Asset& asset) {
  std::string out(asset.size, '\0');
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) throw std::runtime_error("console: inflateInit2");
  z.next_in = const_cast<Bytef*>(asset.gzip.data());
  z.avail_in = static_cast<uInt>(asset.gzip.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  int rc = inflate(&z, Z_FINISH);
  inflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("console: a built-in asset does not inflate");
  return out;
}

}  // namespace

Reply consoleReply(const HttpRequest& request) {
  const std::string path = assetPath(request.path);
  const console::Asset* asset = path.empty() ? nullptr : findAsset(path);
  if (asset == nullptr) {
    Reply r = errorReply(404, console::assets().empty()
                                  ? "this rkgd was built without the console (RKG_WITH_CONSOLE)"
                                  : "no console page " + request.path);
    r.headers.emplace_back("Content-Security-Policy", std::string(kConsoleCsp));
    return r;
  }
  Reply r;
  r.headers.emplace_back("Content-Security-Policy", std::string(kConsoleCsp));
  r.headers.emplace_back("X-Content-Type-Options", "nosniff");
  r.headers.emplace_back("Referrer-Policy", "no-referrer");
  r.headers.emplace_back("Cache-Control", "no-cache");  // revalidated through the ETag
  r.headers.emplace_back("ETag", std::string(asset->etag));
  r.headers.emplace_back("Vary", "Accept-Encoding");
  if (request.header("if-none-match") == asset->etag) {
    r.status = 304;
    return r;
  }
  // Debian's cpp-httplib (built with zlib and brotli) compresses every body whose type starts
  // with "text/" again, after our Content-Encoding. Its test is case-sensitive and media types
  // are not (RFC 9110 §8.3.1): "Text/css" passes it by and means the same to a browser.
  r.contentType = std::string(asset->contentType);
  if (r.contentType.starts_with("text/")) r.contentType[0] = 'T';
  if (acceptsGzip(request.header("accept-encoding"))) {
    r.headers.emplace_back("Content-Encoding", "gzip");
    r.body.assign(reinterpret_cast<const char*>(asset->gzip.data()), asset->gzip.size());
  } else {
    r.body = gunzip(*asset);
  }
  return r;
}

}  // namespace rkg::server
