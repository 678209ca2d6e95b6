// SPDX-License-Identifier: MIT
// Error and JSON replies.
#include "server/reply.h"

#include <nlohmann/json.hpp>

#include "server/error_mapping.h"

namespace rkg::server {

Reply errorReply(int status, const std::string& message) {
  return jsonReply(status, nlohmann::json{{"error", message}, {"status", status}}.dump(
                               -1, ' ', false, nlohmann::json::error_handler_t::replace));
}

Reply errorReply(std::exception_ptr error) {
  HttpError e = httpError(error);
  Reply r = errorReply(e.status, e.message);
  r.headers = std::move(e.headers);
  return r;
}

Reply jsonReply(int status, std::string body) {
  Reply r;
  r.status = status;
  r.contentType = "application/json";
  r.body = std::move(body);
  return r;
}

}  // namespace rkg::server
