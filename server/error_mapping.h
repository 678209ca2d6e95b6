// SPDX-License-Identifier: MIT
// The one place where an exception of any layer becomes an HTTP status and message.
#pragma once

#include <exception>
#include <string>
#include <utility>
#include <vector>

namespace rkg::server {

/// What a failed request is answered with.
struct HttpError {
  int status = 500;
  std::string message;
  /// Extra headers the status calls for: Allow (405), Retry-After (503), WWW-Authenticate (401).
  std::vector<std::pair<std::string, std::string>> headers;
};

/// Maps every exception a route can meet to its answer (server/README.md has the table):
/// the protocol's own refusals keep their status; malformed input (query, RDF, task) is 400;
/// a configured limit 400 naming it; a refused LOAD 403; a failed execution (an update's
/// DROP of a missing graph, an evaluation error, storage) 500; a missing feature 501; a
/// stopped writer, a cancelled query or a driver fault 503; a deadline 504. Anything else is
/// 500 with its message, and a non-exception "internal error".
HttpError httpError(std::exception_ptr error);

}  // namespace rkg::server
