// SPDX-License-Identifier: MIT
// An HTTP answer as a value, produced by the routes and sent by the HTTP adapter.
#pragma once

#include <exception>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rkg::server {

/// An HTTP answer. With `stream` set, the body is produced by it in chunks after the headers
/// are sent: it calls `write` per chunk, which returns false when the client went away. A
/// stream that throws cuts the answer: chunked encoding then ends without its final chunk and
/// the connection closes, so the client can tell the answer is incomplete (and rkgd logs it).
struct Reply {
  using Write = std::function<bool(std::string_view)>;
  int status = 200;
  std::string contentType;
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  std::function<void(const Write& write)> stream;
};

/// The reply for `error` (server/error_mapping.h decides the status). The body is JSON:
/// {"error": message, "status": code}.
Reply errorReply(std::exception_ptr error);
/// A JSON error reply.
Reply errorReply(int status, const std::string& message);
/// A JSON reply.
Reply jsonReply(int status, std::string body);

}  // namespace rkg::server
