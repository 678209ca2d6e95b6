// SPDX-License-Identifier: MIT
// The web console's routes: its pages and assets, built into rkgd (server/console/).
#pragma once

#include <string_view>

#include "server/endpoint.h"
#include "server/protocol.h"

namespace rkg::server {

/// The Content-Security-Policy of every console reply: everything from this origin only.
/// Styles also allow 'unsafe-inline' (YASGUI, CodeMirror and DataTables set style attributes
/// and inject <style> elements); scripts do not.
inline constexpr std::string_view kConsoleCsp =
    "default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data: blob:; font-src 'self' data:; connect-src 'self'; object-src 'none'; "
    "base-uri 'none'; form-action 'self'; frame-ancestors 'none'";

/// GET (and HEAD) of `/` (the query page), `/ui/tasks` (the task list), `/ui/tasks/{id}`
/// (the live task view), `/ui/kb` (the knowledge base) and `/ui/assets/...`. Gzipped when
/// the client accepts it, 304 for a matching If-None-Match, 404 for anything else.
Reply consoleReply(const HttpRequest& request);

}  // namespace rkg::server
