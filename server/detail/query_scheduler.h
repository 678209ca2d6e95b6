// SPDX-License-Identifier: MIT
// Where and how a query runs: on the HTTP thread when its last run was cheap, else on a query
// thread, with its answer whole when small and streamed when large, always within its deadline.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "server/config.h"
#include "server/detail/cheap_queries.h"
#include "server/detail/query_pool.h"
#include "server/metrics.h"
#include "server/negotiation.h"
#include "server/query_service.h"
#include "server/reply.h"
#include "server/thread_policy.h"
#include "storage/writer_queue.h"

namespace rkg::server::detail {

/// A query ready to run.
struct QueryRun {
  std::shared_ptr<PreparedQuery> prepared;
  AnswerFormat format;
  /// The deadline counts from the request's arrival: it bounds parsing, planning, evaluation
  /// and the streaming of the answer.
  QueryLimits limits;
  std::uint64_t key = 0;  ///< the memo key (text and dataset)
};

/// The key of a query request in the memo of cheap queries: its text and protocol dataset.
std::uint64_t queryKey(const QueryRequest& request);

/// Runs queries for the HTTP threads. A query whose last run took at most cheap-query-us of
/// CPU runs on the calling HTTP thread, at its priority, at most cores - 1 at once (one core
/// stays for writes); the others run on the query pool and hand their answer over in chunks.
class QueryScheduler {
 public:
  QueryScheduler(const ServerConfig& config, storage::WriterQueue& writer, Metrics& metrics,
                 const ThreadPolicy& policy);
  /// Waits for queries still running (their replies' streams may be gone already).
  ~QueryScheduler();

  /// The answer kind of `key` if its last run was cheap (it may then skip a parse).
  std::optional<AnswerKind> cheapKind(std::uint64_t key) const;
  /// Answers the query. An answer of up to 64 KiB goes out whole, with the right status even
  /// for a late error; a larger one streams while the query runs, and is cut (the answer
  /// ends without its final chunk) if the deadline passes.
  Reply run(QueryRun query);

 private:
  /// The run on this thread; nullopt when the query has to run on the pool instead (its
  /// answer outgrew a whole reply, or the HTTP-thread cap stopped it, or no slot was free).
  std::optional<Reply> runHere(const QueryRun& query);
  Reply runOnPool(QueryRun query);

  const ServerConfig& config_;
  storage::WriterQueue& writer_;
  Metrics& metrics_;
  CheapQueries cheap_;
  int inlineSlots_ = 1;
  /// Query threads, kept between queries (starting a thread per query cost more than a
  /// small query itself). Declared last: destroyed first, while what its tasks use exists.
  QueryPool pool_;
};

}  // namespace rkg::server::detail
