// SPDX-License-Identifier: MIT
// Query runs on the HTTP thread or the query pool, whole or streamed, within their deadline.
#include "server/detail/query_scheduler.h"

#include <atomic>
#include <chrono>
#include <string>
#include <thread>

#include "query/error.h"
#include "server/detail/chunk_channel.h"
#include "server/log.h"
#include "storage/clock.h"
#include "storage/rdf_writer.h"

namespace rkg::server::detail {
namespace {

using Clock = std::chrono::steady_clock;

/// Answers up to this size go out whole (Content-Length, the right status even for a late
/// error); beyond, the reply streams while the query runs.
constexpr std::size_t kWholeReplyBytes = 64u << 10;

// A query whose last run took at most cheap-query-us of CPU (default 1 ms) runs on the HTTP
// thread, at the HTTP thread's priority: no hand-off to a query thread and back (each a
// wake-up of another thread, tens of microseconds here, and a SCHED_IDLE query thread waits
// behind any other work on its core). The bound keeps such runs too short to hold up a write.
/// An HTTP-thread run is judged by wall time (the thread's CPU clock is a system call, two
/// cost ~4 us here; the steady clock is not), which also counts time other threads had the
/// core: past this (a scheduler tick of other work on top of the CPU bound) it is forgotten,
/// and its next run, on the pool, measures its CPU time again.
constexpr std::chrono::nanoseconds kCheapWall = std::chrono::milliseconds(4);
/// An HTTP-thread run is stopped (through the query's deadline) after this long and runs
/// again on the pool: a query that was cheap and is not any more (the data grew) holds the
/// HTTP thread's priority this long at most.
constexpr std::chrono::nanoseconds kHereCap = std::chrono::milliseconds(20);
/// How long a query past its deadline may take to stop before the HTTP side answers 504.
constexpr std::chrono::milliseconds kStopGrace{250};

using storage::threadCpuTime;

int queryThreads(const ServerConfig& config) {
  return config.queryThreads > 0
             ? config.queryThreads
             : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

/// Runs `prepared` on a snapshot taken now, writing the answer in `format` to `sink`. The
/// snapshot ends when this returns.
void runQuery(storage::WriterQueue& writer, PreparedQuery& prepared, const QueryLimits& limits,
              const AnswerFormat& format, const query::results::ChunkSink& sink) {
  storage::WriterQueue::Read snapshot = writer.read();  // waits while the log gate is closed
  if (const auto* results = std::get_if<query::results::Format>(&format.format)) {
    auto out = query::results::makeWriter(*results, sink);
    prepared.run(*snapshot, limits, out.get(), nullptr);
  } else {
    storage::RdfWriter out(std::get<storage::RdfSyntax>(format.format), sink);
    TripleSink triples = [&](const storage::TermView& s, const storage::TermView& p,
                             const storage::TermView& o) { out.write(s, p, o); };
    prepared.run(*snapshot, limits, nullptr, &triples);
    out.finish();
  }
}

/// Counts a running query for the concurrency limit; released when the reply is gone.
class QuerySlot {
 public:
  explicit QuerySlot(std::atomic<int>& running) : running_(running) { ++running_; }
  ~QuerySlot() { --running_; }
  QuerySlot(const QuerySlot&) = delete;
  QuerySlot& operator=(const QuerySlot&) = delete;

 private:
  std::atomic<int>& running_;
};

/// A query running on a pool thread. The task holds it until the query has stopped, so the
/// concurrency slot is released only then.
struct QueryJob {
  ChunkChannel channel;
  std::unique_ptr<QuerySlot> slot;
};

/// The HTTP side's hold on a job: dropping it (reply sent, client gone) stops the query.
struct JobHandle {
  explicit JobHandle(std::shared_ptr<QueryJob> j) : job(std::move(j)) {}
  ~JobHandle() { job->channel.close(); }
  JobHandle(const JobHandle&) = delete;
  JobHandle& operator=(const JobHandle&) = delete;
  std::shared_ptr<QueryJob> job;
};

}  // namespace

std::uint64_t queryKey(const QueryRequest& r) {
  std::uint64_t h = std::hash<std::string_view>{}(r.text);
  auto mix = [&h](std::uint64_t v) { h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2); };
  mix(r.unionDefaultGraph ? 1 : 2);
  for (const auto& g : r.defaultGraphs) mix(std::hash<std::string>{}(g));
  mix(3);
  for (const auto& g : r.namedGraphs) mix(std::hash<std::string>{}(g));
  return h;
}

QueryScheduler::QueryScheduler(const ServerConfig& config, storage::WriterQueue& writer,
                               Metrics& metrics, const ThreadPolicy& policy)
    : config_(config),
      writer_(writer),
      metrics_(metrics),
      inlineSlots_(std::max(1, queryThreads(config) - 1)),
      pool_(queryThreads(config), [policy] { enterQueryClass(policy); }) {}

QueryScheduler::~QueryScheduler() = default;

std::optional<AnswerKind> QueryScheduler::cheapKind(std::uint64_t key) const {
  if (auto shape = cheap_.find(key)) return static_cast<AnswerKind>(*shape);
  return std::nullopt;
}

Reply QueryScheduler::run(QueryRun query) {
  if (cheap_.find(query.key))
    if (auto reply = runHere(query)) return std::move(*reply);
  return runOnPool(std::move(query));
}

std::optional<Reply> QueryScheduler::runHere(const QueryRun& query) {
  Reply r;
  r.contentType = query.format.contentType;
  std::exception_ptr error;
  bool again = false;  // the answer outgrew a whole reply, or the cap stopped the run
  const bool ran = pool_.tryRunHere(inlineSlots_, [&] {
    QuerySlot slot(metrics_.queriesRunning);
    const auto start = Clock::now();
    QueryLimits here = query.limits;
    const bool capped = !here.deadline || *here.deadline > start + kHereCap;
    if (capped) here.deadline = start + kHereCap;
    std::atomic<bool> outgrown{false};  // the engine stops (QueryCancelled) once it is set
    here.cancel = &outgrown;
    try {
      runQuery(writer_, *query.prepared, here, query.format, [&](std::string_view chunk) {
        if (outgrown) return;
        if (r.body.size() + chunk.size() > kWholeReplyBytes)
          outgrown = true;
        else
          r.body += chunk;
      });
    } catch (const query::QueryCancelled&) {
      if (!outgrown) error = std::current_exception();
    } catch (const query::DeadlineExceeded&) {
      again = capped;  // stopped by the cap, not by the query's own deadline
      if (!capped) error = std::current_exception();
    } catch (...) {
      error = std::current_exception();
    }
    again = again || outgrown;
    if (again || Clock::now() - start > kCheapWall) cheap_.remove(query.key);
  });
  if (!ran || (again && !error)) return std::nullopt;
  if (error) return errorReply(error);
  ++metrics_.queriesHere;
  return r;
}

Reply QueryScheduler::runOnPool(QueryRun query) {
  // The query runs on a pool thread and hands chunks over a bounded channel. The reply
  // waits for the first chunk: a query that fails before producing one (deadline, error)
  // still gets its status, a small answer goes out whole, a large one streams.
  auto job = std::make_shared<QueryJob>();
  auto handle = std::make_shared<JobHandle>(job);
  QueryLimits limits = query.limits;
  limits.cancel = &job->channel.cancelled();
  job->slot = std::make_unique<QuerySlot>(metrics_.queriesRunning);
  const AnswerKind kind = query.prepared->kind();
  // The pool's threads run in the query class: a heavy query mix must not starve the writer.
  pool_.post([this, job, prepared = query.prepared, limits, format = query.format, key = query.key,
              kind]() mutable {
    ChunkChannel* channel = &job->channel;
    std::exception_ptr error;
    std::size_t bytes = 0;
    const auto cpu = threadCpuTime();
    try {
      if (!channel->cancelled()) {
        runQuery(writer_, *prepared, limits, format, [channel, &bytes](std::string_view c) {
          bytes += c.size();
          channel->push(c);  // false once the reader went: the engine then sees `cancel`
        });
        if (config_.cheapQueryMicros > 0 &&
            threadCpuTime() - cpu <= std::chrono::microseconds(config_.cheapQueryMicros) &&
            bytes <= kWholeReplyBytes)
          cheap_.add(key, static_cast<unsigned>(kind));
      }
    } catch (...) {
      if (!channel->cancelled()) error = std::current_exception();
    }
    // The read transaction (ended in runQuery) and the concurrency slot end before the reply
    // can go out: a client that got its answer may run its next query at once.
    prepared.reset();
    job->slot.reset();
    channel->finish(error);
    job.reset();
  });
  const auto deadline = limits.deadline;
  ChunkChannel& channel = handle->job->channel;
  Reply r;
  r.contentType = query.format.contentType;
  if (!channel.waitForOutput(kWholeReplyBytes, deadline)) {
    // The query stops at its next check (the engine checks per row); it gets a moment so
    // that its concurrency slot is free before the 504 reaches the client.
    channel.close();
    channel.waitFinished(Clock::now() + kStopGrace);
    return errorReply(std::make_exception_ptr(query::DeadlineExceeded()));
  }
  if (channel.done()) {
    if (auto error = channel.error()) return errorReply(error);
    r.body = channel.drain();
    return r;
  }
  r.stream = [handle, deadline](const Reply::Write& write) {
    ChunkChannel& channel = handle->job->channel;
    std::string chunk;
    for (;;) {
      switch (channel.pop(chunk, deadline)) {
        case ChunkChannel::Pop::Chunk:
          if (!write(chunk)) {
            channel.close();
            return;
          }
          break;
        case ChunkChannel::Pop::End:
          if (auto error = channel.error()) std::rethrow_exception(error);
          return;
        case ChunkChannel::Pop::Late:
          channel.close();
          throw query::DeadlineExceeded();
      }
    }
  };
  return r;
}

}  // namespace rkg::server::detail
