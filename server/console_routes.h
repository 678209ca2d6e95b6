// SPDX-License-Identifier: MIT
// The web console's routes: its pages and assets, built into rkgd (server/console/).
#pragma once

#include <string_view>

#include "server/endpoint.h"
#include "server/protocol.h"
#include "storage/quad_store.h"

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

/// GET /ui/api/statuses?graph=IRI&after=N[&to=M][&limit=K]: the live task view's store read.
/// For every node with an event (`node sem:hasSubEvent e`, `e kgs:tickIndex i`, `e kgs:hasStatus
/// s`) in history graph IRI with a tick index above N (and at most M), its latest status and tick
/// (a halt wins over a tick of the same index). Reads the store's indexes directly (one range scan
/// over the tick indexes, two point lookups an event), not through the query engine, so its cost is
/// the events since tick N, whatever the history's length and however busy the query
/// threads are. At most K events (default 5,000, at most 200,000) a reply, cut at a tick
/// boundary: `"more": true` and `"upTo"` (the last tick read whole) tell the client to ask
/// again from there. JSON: {"after", "upTo", "more", "events", "statuses": [{"node",
/// "status", "tick"}]}; `upTo` is `after` when nothing newer exists (or the graph does not).
Reply consoleStatuses(const storage::QuadStore& store, const HttpRequest& request);

/// GET /ui/api/graph?graph=IRI[&limit=K]: every triple of a small graph (a task's tree, an
/// experience) as {"graph", "triples": [[s, p, o], ...]}, each term as its value (an IRI, a
/// literal's lexical form), read by one scan of the graph without the query engine. A graph
/// of more than K quads (default 20,000, at most 200,000) is refused with 413 naming the
/// limit; a graph that does not exist has no triples.
Reply consoleGraph(const storage::QuadStore& store, const HttpRequest& request);

}  // namespace rkg::server
