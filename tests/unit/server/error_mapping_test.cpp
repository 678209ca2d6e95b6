// SPDX-License-Identifier: MIT
// The one mapping of exceptions to HTTP statuses, per layer.
#include "server/error_mapping.h"

#include <gtest/gtest.h>

#include "query/error.h"
#include "server/protocol.h"
#include "server/reply.h"
#include "storage/error.h"
#if RKG_WITH_EXECUTOR
#include "drivers/types.h"
#include "executor/error.h"
#endif

using namespace rkg;
using server::httpError;

namespace {
template <class E>
server::HttpError mapped(E e) {
  return httpError(std::make_exception_ptr(std::move(e)));
}
}  // namespace

TEST(ErrorMapping, ProtocolErrorsKeepTheirStatusAndHeaders) {
  auto e = mapped(server::ProtocolError(405, "no", {{"Allow", "GET, POST"}}));
  EXPECT_EQ(e.status, 405);
  EXPECT_EQ(e.message, "no");
  ASSERT_EQ(e.headers.size(), 1u);
  EXPECT_EQ(e.headers[0].first, "Allow");
}

TEST(ErrorMapping, MalformedInputAndLimitsAre400) {
  EXPECT_EQ(mapped(query::ParseError("bad", 1, 2)).status, 400);
  auto syntax = mapped(storage::SyntaxError("bad token", 3, 4));
  EXPECT_EQ(syntax.status, 400);
  EXPECT_EQ(syntax.message, "line 3, column 4: bad token");
  auto limit = mapped(query::LimitExceeded("max-expression-depth", 1000, "nesting"));
  EXPECT_EQ(limit.status, 400);
  EXPECT_NE(limit.message.find("max-expression-depth = 1000"), std::string::npos);
}

TEST(ErrorMapping, AFailedExecutionIs500AndARefusedLoad403) {
  using K = query::UpdateError::Kind;
  EXPECT_EQ(mapped(query::UpdateError(K::Failed, "DROP: graph <g> does not exist")).status, 500);
  EXPECT_EQ(mapped(query::UpdateError(K::Forbidden, "LOAD")).status, 403);
  EXPECT_EQ(mapped(query::EvaluationError("boom")).status, 500);
  EXPECT_EQ(mapped(storage::StorageError("disk")).status, 500);
}

TEST(ErrorMapping, TimeoutsStopsAndMissingFeatures) {
  EXPECT_EQ(mapped(query::DeadlineExceeded()).status, 504);
  EXPECT_EQ(mapped(query::QueryCancelled()).status, 503);
  EXPECT_EQ(mapped(storage::WriterStopped()).status, 503);
  EXPECT_EQ(mapped(query::NotImplemented("SERVICE")).status, 501);
}

#if RKG_WITH_EXECUTOR
TEST(ErrorMapping, TaskErrorKindsAndDriverFaults) {
  using K = executor::TaskErrorKind;
  EXPECT_EQ(mapped(executor::TaskError(K::Invalid, "depth")).status, 400);
  EXPECT_EQ(mapped(executor::TaskError(K::NotFound, "no task")).status, 404);
  EXPECT_EQ(mapped(executor::TaskError(K::Conflict, "taken")).status, 409);
  EXPECT_EQ(mapped(executor::TaskError(K::Unavailable, "busy")).status, 503);
  EXPECT_EQ(mapped(drivers::DriverError(drivers::Fault::Communication, "gone")).status, 503);
}
#endif

TEST(ErrorMapping, AnythingElseIs500WithItsMessage) {
  auto e = mapped(std::runtime_error("odd"));
  EXPECT_EQ(e.status, 500);
  EXPECT_EQ(e.message, "odd");
  EXPECT_EQ(httpError(std::make_exception_ptr(42)).status, 500);
}

TEST(ErrorMapping, ErrorRepliesAreJson) {
  server::Reply r = server::errorReply(std::make_exception_ptr(query::DeadlineExceeded()));
  EXPECT_EQ(r.status, 504);
  EXPECT_EQ(r.contentType, "application/json");
  EXPECT_EQ(r.body, R"({"error":"query deadline exceeded","status":504})");
}
