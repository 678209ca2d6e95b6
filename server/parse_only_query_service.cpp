// SPDX-License-Identifier: MIT
// The stand-in query service of builds without the query engine: parse, then 501.
#include "query/parse/parser.h"
#include "server/query_service.h"

namespace rkg::server {
namespace {

class ParseOnlyQueryService final : public QueryService {
 public:
  std::unique_ptr<PreparedQuery> prepare(const QueryRequest& request) override {
    (void)query::parse::parseQuery(request.text);
    throw NotImplemented("this build of rkgd has no query engine yet; only updates are served");
  }
};

}  // namespace

std::unique_ptr<QueryService> makeParseOnlyQueryService() {
  return std::make_unique<ParseOnlyQueryService>();
}

}  // namespace rkg::server
