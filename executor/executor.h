// SPDX-License-Identifier: MIT
// The executor thread: pulls queued tasks from the store, specifies, ticks, conceptualizes,
// abstracts and unions them into the knowledge base (paper Algorithm 1).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <thread>

#include "executor/abstraction.h"
#include "executor/bt/clock.h"
#include "executor/bt/registry.h"
#include "executor/conceptualizer.h"
#include "executor/task/task_graph.h"
#include "storage/quad_store.h"
#include "storage/writer_queue.h"

namespace rkg::executor {

struct ExecutorOptions {
  task::Namespaces namespaces;
  /// Virtual time: the executor sets this clock to each tick's due time instead of sleeping,
  /// so a task runs as fast as it can be ticked. Null: the steady clock and real sleeps.
  bt::VirtualClock* virtualClock = nullptr;
  /// With virtualClock: at most this many virtual seconds per wall-clock second (1: in step
  /// with the wall clock, like a real robot; 10: ten times faster); 0: as fast as possible.
  double pace = 0;
  /// Wall-clock milliseconds since the epoch at the start of a task (sem:hasTimeStamp of a tick
  /// is this plus the tree clock's elapsed time). System clock when empty.
  std::function<std::int64_t()> wallMillis;
  /// A task that has not completed after this many ticks fails (0: no limit).
  std::uint64_t maxTicksPerTask = 0;
  /// How often the idle executor thread looks for queued tasks it was not told about.
  std::chrono::milliseconds pollInterval{200};
  /// Keep the raw tick instances of a successful task after abstraction (failed and
  /// cancelled tasks always keep them).
  bool retainRawTicks = true;
  /// Called after each tick with how long the tick took, conceptualization included (for
  /// measurements; keep it cheap).
  std::function<void(std::chrono::nanoseconds)> tickTimer;
  /// The store's one writer queue (rkgd's): the executor's own writes (task states, the
  /// specified tree, the experience) go through it. Null: QuadStore::write() directly. Tick
  /// events go through the EventWriter (a StoreEventWriter over the same queue in rkgd).
  storage::WriterQueue* writerQueue = nullptr;
  /// The executor thread's SCHED_FIFO priority while it ticks in real time (0: the normal
  /// class; unpaced virtual time always runs in it), so a tick due is not held up by
  /// queries until the scheduler's next tick.
  int realtimePriority = 0;
};

/// Something that happened to a task, for subscribers (SSE).
struct TaskEvent {
  enum class Kind { State, Tick };
  Kind kind = Kind::State;
  std::string taskId;
  task::TaskState state = task::TaskState::Queued;
  std::uint64_t tick = 0;
  bt::Status rootStatus = bt::Status::Idle;
  std::string currentNode;  ///< the Running leaf of the tick, else the last node ticked
  std::string message;      ///< why a task failed
  /// {"task": .., "kind": "state"|"tick", ...}
  std::string toJson() const;
};

/// What the executor knows about the task it is running.
struct LiveTask {
  std::string taskId;
  std::uint64_t ticks = 0;
  bt::Status rootStatus = bt::Status::Idle;
  std::string currentNode;
};

/// Fills in what a task graph leaves open (issue 7: constraints from the knowledge base).
/// Receives the task and a read snapshot of the store. The default does nothing.
using SpecifyHook = std::function<void(task::TaskDescription&, const storage::Snapshot&)>;

/// The world a task's action nodes act on (a robot, the simulator), seen by the executor at
/// three points of a run, so that the world advances in one place and never inside a tick.
/// The engine knows only this interface; executor/robot implements it.
class TaskEnvironment {
 public:
  virtual ~TaskEnvironment() = default;
  /// After specification, before the tree is built: prepare the world for `task` (its scene,
  /// perception). An exception fails the task with its message, before any tick.
  virtual void beginTask(const task::TaskDescription& task) = 0;
  /// Between two root ticks: let the world run for one tick period (running actions perform
  /// their control steps meanwhile). With a virtual clock this is what moves time forward; in
  /// real time it runs before the executor waits for the next tick's due time.
  virtual void advance(std::chrono::nanoseconds period) = 0;
  /// After the last tick, whatever the outcome (the tree is halted or finished): stop motion.
  virtual void endTask(const task::TaskDescription& task, bool succeeded) = 0;
};

class Executor {
 public:
  /// `registry` holds every node type a task may use; add robot actions (constraint servoing)
  /// with registry().addStatefulAction before start().
  Executor(storage::QuadStore& store, bt::NodeRegistry registry, EventWriter& writer,
           ExecutorOptions options = {});
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  /// Starts the executor thread, which runs queued tasks one after another. Tasks a previous
  /// process left kgs:Executing are first marked kgs:Failed. A queued task whose graph cannot
  /// be read (invalid, or past the registry's tree limits, e.g. stored by an older version)
  /// fails with the reason in rdfs:comment when it is pulled, before anything recurses over it.
  /// True when the thread runs at options.realtimePriority (false when that is 0, unpaced, already
  /// started, or the process may not).
  bool start();
  /// Cancels the running task (state kgs:Cancelled) and joins the thread.
  void stop();
  /// Pulls the oldest queued task and runs it to its end on the calling thread; false if no
  /// task is queued. (What the thread does in a loop; tests call it directly.)
  bool runNext();
  /// Tells the thread a task was queued.
  void wake();
  /// Asks for the task to be cancelled at its next tick; false if it is not being run.
  bool requestCancel(std::string_view taskId);

  void setSpecifier(SpecifyHook hook) { specify_ = std::move(hook); }
  /// The world the action nodes act on (must outlive the executor; null: none). Set before
  /// start().
  void setEnvironment(TaskEnvironment* environment) { environment_ = environment; }
  /// Called on the executor thread for every state change and tick. Keep it short.
  void setListener(std::function<void(const TaskEvent&)> listener) {
    listener_ = std::move(listener);
  }
  std::optional<LiveTask> live(std::string_view taskId) const;
  /// The task being run, if any (for /metrics).
  std::optional<LiveTask> current() const;

  bt::NodeRegistry& registry() { return registry_; }
  const bt::NodeRegistry& registry() const { return registry_; }
  const task::Vocabulary& vocabulary() const { return vocab_; }
  const ExecutorOptions& options() const { return options_; }
  /// Runs `fn` in one write transaction and commits it: through options().writerQueue when
  /// set, else a transaction of its own. Rethrows what `fn` throws (nothing is written then).
  void write(const storage::WriterQueue::Write& fn);

 private:
  struct Pulled;
  enum class Outcome { Succeeded, Failed, Cancelled };

  std::optional<Pulled> pull();
  void execute(Pulled& task);
  void recordSpecification(Pulled& task);
  void failInterrupted();
  /// True when some task graph says kgs:hasTaskState kgs:<state> (a read, no write).
  bool anyTaskIn(task::TaskState state) const;
  Outcome tick(Pulled& task, bt::Tree& tree, Conceptualizer& conceptualizer, TickLog& log,
               std::string& message);
  void finish(Pulled& task, Outcome outcome, const std::string& message,
              const task::TripleSet* experience);
  void emit(const TaskEvent& event);
  std::int64_t wallNow() const;

  storage::QuadStore& store_;
  bt::NodeRegistry registry_;
  EventWriter& writer_;
  ExecutorOptions options_;
  task::Vocabulary vocab_;
  task::TaskGraphCodec codec_;
  SpecifyHook specify_;
  TaskEnvironment* environment_ = nullptr;
  std::function<void(const TaskEvent&)> listener_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool woken_ = false;
  std::set<std::string, std::less<>> cancelRequests_;
  std::optional<LiveTask> live_;
  std::atomic<bool> cancelCurrent_{false};
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace rkg::executor
