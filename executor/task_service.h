// SPDX-License-Identifier: MIT
// The task API the HTTP routes call: submit (JSON or Turtle/TriG), list, get, cancel, and
// event subscriptions for Server-Sent Events. Errors are typed so the server can map them.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "executor/error.h"
#include "executor/executor.h"
#include "storage/rdf_syntax.h"

namespace rkg::executor {

/// A task as GET /tasks/{id} shows it.
struct TaskSummary {
  std::string id;
  std::string iri;
  /// kgs:hasTaskState; nullopt when the task graph names no state the service knows (a graph
  /// written by hand).
  std::optional<task::TaskState> state;
  std::string taskGraph, historyGraph;
  std::string knowledgeGraph;  ///< set once the experience is in the knowledge base
  std::string context;         ///< the context's label
  std::uint64_t ticks = 0;     ///< root ticks recorded (live while Executing)
  std::uint64_t events = 0;    ///< tick-instance events in the history graph
  std::string currentNode;     ///< while Executing: the Running leaf of the last tick
  std::string rootStatus;      ///< while Executing: the root's status after the last tick
  std::string begin, end;      ///< xsd:dateTime lexical forms, empty if not yet
  std::string message;         ///< why it failed or was cancelled
  /// Only in the reply to a submission the service specified: the explanation, a JSON
  /// document (SubmitSpecification::json).
  std::string specification;
  /// The JSON body of GET /tasks/{id} (one element of GET /tasks).
  std::string toJson() const;
};

/// What specifying a submitted task from the knowledge base gave (issue 7).
struct SubmitSpecification {
  bool found = false;
  std::string reason;       ///< why nothing was found (the 400 reply names it)
  std::string json;         ///< the explanation as a JSON document, for the reply
  task::TripleSet triples;  ///< the explanation as RDF, stored with the task graph
};

/// Fills in the tree (and the combination, control mode, objects) of a task that has a context
/// but no tree, on the submitting thread, from a snapshot of the store.
using SubmitSpecifier =
    std::function<SubmitSpecification(task::TaskDescription&, const storage::Snapshot&)>;

/// Keeps a subscription alive; unsubscribes when destroyed.
class Subscription {
 public:
  Subscription() = default;
  Subscription(Subscription&&) noexcept = default;
  Subscription& operator=(Subscription&&) noexcept = default;
  ~Subscription() {
    if (cancel_) cancel_();
  }

 private:
  friend class TaskService;
  explicit Subscription(std::function<void()> cancel) : cancel_(std::move(cancel)) {}
  std::function<void()> cancel_;
};

/// One subscriber's events, for the thread of an SSE connection to drain. Bounded: when full,
/// the oldest tick event is dropped (state events are never dropped), so a slow client never
/// slows the executor.
class TaskEventQueue {
 public:
  explicit TaskEventQueue(std::size_t capacity = 1024) : capacity_(capacity) {}
  void push(const TaskEvent& event);
  /// The next event, or nullopt after `timeout` (an SSE keep-alive is then due).
  std::optional<TaskEvent> pop(std::chrono::milliseconds timeout);
  /// Tick events dropped because the queue was full.
  std::uint64_t dropped() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<TaskEvent> events_;
  std::size_t capacity_;
  std::uint64_t dropped_ = 0;
};

/// The C++ side of the REST task routes. Thread-safe. Submissions are validated completely
/// (syntax, task graph, the registry's tree limits, every node type and parameter against the
/// executor's registry) and stored in one transaction as a task graph with kgs:Queued;
/// nothing is stored otherwise. Every refusal is a TaskError (executor/error.h): Invalid
/// (the message names the JSON path or node IRI and the problem, or the limit), NotFound,
/// Conflict (an id already taken, cancelling a finished task).
class TaskService {
 public:
  /// Installs itself as the executor's listener.
  TaskService(storage::QuadStore& store, Executor& executor);
  ~TaskService();

  /// POST /tasks with a JSON body (json_task.h). Returns the queued task (Location:
  /// location(summary.id)).
  TaskSummary submitJson(std::string_view body);
  /// POST /tasks with a Turtle or TriG task graph: one kgs:Task, its tree and context; the
  /// statements go into the task's graph whatever graph the document names.
  TaskSummary submitRdf(std::string_view text, storage::RdfSyntax syntax);
  /// Dispatches on the media type: application/json, text/turtle, application/trig.
  TaskSummary submit(std::string_view body, std::string_view mediaType);
  /// GET /tasks: every task in the store, oldest first.
  std::vector<TaskSummary> list() const;
  /// GET /tasks/{id}.
  TaskSummary get(std::string_view id) const;
  /// POST /tasks/{id}/cancel: a queued task is cancelled at once, a running one at its next
  /// tick (the returned state may still be Executing).
  TaskSummary cancel(std::string_view id);
  /// GET /tasks/{id}/events: `callback` receives every later event of the task on the
  /// executor thread (copy and return quickly; TaskEvent::toJson is the SSE data line).
  Subscription subscribe(std::string_view id, std::function<void(const TaskEvent&)> callback);

  /// subscribe() into a queue: GET /tasks/{id}/events pops from it on its own thread.
  Subscription subscribe(std::string_view id, const std::shared_ptr<TaskEventQueue>& queue) {
    return subscribe(id, [queue](const TaskEvent& e) { queue->push(e); });
  }

  static std::string location(std::string_view id) { return "/tasks/" + std::string(id); }

  /// Specify tasks submitted without a tree at submission: the reply then carries the
  /// explanation, a context that cannot be specified is InvalidInput naming why, and the task
  /// graph is stored with its tree and explanation in one transaction. Without a specifier a
  /// tree-less task is stored as it is (the executor's SpecifyHook may fill it in). Set it
  /// before serving requests.
  void setSpecifier(SubmitSpecifier specifier) { specifier_ = std::move(specifier); }

 private:
  TaskSummary store(task::TripleSet triples, const task::TaskDescription& description);
  /// Specifies `description` when it has no tree and a specifier is set; "" or the JSON.
  SubmitSpecification specifyIfNeeded(task::TaskDescription& description,
                                      const std::string& contextPath) const;
  void validate(const task::TaskDescription& description) const;
  std::string nextId();
  void dispatch(const TaskEvent& event);
  TaskSummary summarize(const storage::Snapshot& snap, const std::string& taskIri,
                        storage::TermId graph) const;

  storage::QuadStore& store_;
  Executor& executor_;
  task::TaskGraphCodec codec_;
  std::mutex submitMutex_;
  std::uint64_t counter_ = 0;
  SubmitSpecifier specifier_;

  struct Subscribers;
  std::shared_ptr<Subscribers> subscribers_;
};

}  // namespace rkg::executor
