// SPDX-License-Identifier: MIT
// The executor: pull -> specify -> tick -> conceptualize -> abstract -> union.
#include "executor/executor.h"

#include <pthread.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "executor/abstraction.h"

namespace rkg::executor {

using storage::Term;
using storage::TermId;
using task::Vocabulary;

/// A task taken from the store: its graph, its description, or why it cannot run.
struct Executor::Pulled {
  std::string id;
  std::string iri;
  std::string graph;
  task::TaskDescription description;
  std::string invalid;  ///< a TaskGraphError message: the task fails without ticking
};

Executor::Executor(storage::QuadStore& store, bt::NodeRegistry registry, EventWriter& writer,
                   ExecutorOptions options)
    : store_(store),
      registry_(std::move(registry)),
      writer_(writer),
      options_(std::move(options)),
      vocab_(options_.namespaces),
      codec_(vocab_, &registry_) {}

Executor::~Executor() { stop(); }

// ------------------------------------------------------------------- the pipeline

bool Executor::runNext() {
  std::optional<Pulled> task = pull();  // the oldest kgs:Queued task, now kgs:Executing
  if (!task) return false;
  try {
    execute(*task);
  } catch (const std::exception& e) {  // the store or the event writer failed
    finish(*task, Outcome::Failed, std::string("executor error: ") + e.what(), nullptr);
  }
  return true;
}

void Executor::execute(Pulled& task) {
  if (!task.invalid.empty()) return finish(task, Outcome::Failed, task.invalid, nullptr);

  // Specify: fill in what the task graph leaves open from the knowledge base (issue 7).
  const bool hadTree = task.description.tree.has_value();
  if (specify_) specify_(task.description, store_.read());
  if (!hadTree && task.description.tree) recordSpecification(task);
  if (!task.description.tree)
    return finish(task, Outcome::Failed, "the task has no behaviour tree and none was specified",
                  nullptr);

  // Build the tree; node ids map to the abstract node events of the task graph.
  const bt::Clock& clock = options_.virtualClock != nullptr
                               ? static_cast<const bt::Clock&>(*options_.virtualClock)
                               : bt::SteadyClock::instance();
  std::optional<bt::Tree> tree;
  try {
    tree.emplace(registry_.build(*task.description.tree, {.clock = &clock}));
  } catch (const bt::BtError& e) {
    return finish(task, Outcome::Failed, std::string("invalid tree: ") + e.what(), nullptr);
  }
  if (environment_ != nullptr) {
    try {
      environment_->beginTask(task.description);
    } catch (const std::exception& e) {
      return finish(task, Outcome::Failed, std::string("environment: ") + e.what(), nullptr);
    }
  }
  TreeNodes nodes;
  for (const bt::Node* n : tree->nodes()) {
    nodes.iris.push_back(codec_.nodeIri(task.description, n->name()));
    nodes.classes.push_back(codec_.nodeClass(bt::NodeSpec{n->type(), n->name(), n->params(), {}}));
  }

  // Tick and conceptualize, until Success, Failure or cancellation.
  ConceptualizerSetup setup{vocab_.historyGraph(task.id),
                            task.description.actor,
                            task.description.place,
                            nodes.iris,
                            nodes.classes,
                            vocab_.namespaces().kgs,
                            vocab_.namespaces().revt};
  Conceptualizer conceptualizer(std::move(setup), writer_);
  TickLog log;
  std::string message;
  Outcome outcome;
  try {
    outcome = tick(task, *tree, conceptualizer, log, message);
  } catch (...) {
    if (environment_ != nullptr) environment_->endTask(task.description, false);
    throw;
  }
  if (environment_ != nullptr)
    environment_->endTask(task.description, outcome == Outcome::Succeeded);
  writer_.flush();

  // Abstract and union: only a success becomes experience in the knowledge base.
  if (outcome != Outcome::Succeeded) return finish(task, outcome, message, nullptr);
  const task::TripleSet experience = abstractExperience(task.description, nodes, log, codec_);
  finish(task, outcome, message, &experience);
}

// ------------------------------------------------------------------- the stages

std::optional<Executor::Pulled> Executor::pull() {
  // The idle thread polls: look first, so that a poll that finds nothing never writes.
  if (!anyTaskIn(task::TaskState::Queued)) return std::nullopt;
  std::optional<Pulled> pulled;
  write([&](storage::WriteTxn& txn) {
    pulled.reset();  // a replay starts over
    auto stateP = txn.lookup(Term::iri(vocab_.kgs("hasTaskState")));
    auto queued = txn.lookup(Term::iri(vocab_.state(task::TaskState::Queued)));
    if (!stateP || !queued) return;
    storage::QuadPattern pattern;
    pattern.p = *stateP;
    pattern.o = *queued;
    pattern.namedGraphsOnly = true;
    auto cursor = txn.scan(pattern);
    std::optional<storage::Quad> oldest;  // graphs get ids in the order tasks were stored
    for (storage::Quad q; cursor.next(q);)
      if (!oldest || q.g < oldest->g) oldest = q;
    if (!oldest) return;

    Pulled task;
    task.iri = txn.decode(oldest->s).value;
    task.graph = txn.decode(oldest->g).value;
    task.id = std::string(task::localName(task.iri));
    txn.erase(*oldest);
    txn.insert({oldest->s, *stateP, txn.intern(Term::iri(vocab_.state(task::TaskState::Executing))),
                oldest->g});
    txn.insert({oldest->s, txn.intern(Term::iri(Vocabulary::sem("hasBeginTimeStamp"))),
                txn.intern(Term::literal(dateTimeLexical(wallNow()), Vocabulary::xsd("dateTime"))),
                oldest->g});
    try {
      task.description = codec_.fromRdf(task::TripleSet::fromGraph(txn, oldest->g));
    } catch (const task::TaskGraphError& e) {
      task.invalid = e.what();
    } catch (const std::exception& e) {  // never leave it Queued to be pulled (and fail) again
      task.invalid = std::string("cannot read the task graph: ") + e.what();
    }
    pulled = std::move(task);
  });
  if (!pulled) return std::nullopt;
  Pulled& task = *pulled;
  {
    std::lock_guard lock(mutex_);
    live_ = LiveTask{task.id, 0, bt::Status::Idle, {}};
    cancelCurrent_ = cancelRequests_.erase(task.id) > 0;
  }
  emit({TaskEvent::Kind::State, task.id, task::TaskState::Executing});
  return pulled;
}

void Executor::recordSpecification(Pulled& task) {
  // The specified tree becomes part of the task graph (G_i of Algorithm 1).
  task::TaskDescription written = task.description;
  written.state.clear();
  const task::TripleSet triples = codec_.toRdf(written);
  write([&](storage::WriteTxn& txn) {
    const TermId g = txn.intern(Term::iri(task.graph));
    for (const task::Triple& t : triples.triples())
      txn.insert({txn.intern(t.s), txn.intern(t.p), txn.intern(t.o), g});
  });
}

namespace {

/// Feeds each tick's trace to the conceptualizer and the tick log, with its wall time.
class TickRecorder final : public bt::TickObserver {
 public:
  TickRecorder(Conceptualizer& c, TickLog& log, bt::Clock::TimePoint start,
               std::int64_t startMillis)
      : conceptualizer_(c), log_(log), start_(start), startMillis_(startMillis) {}
  void onTick(const bt::TickTrace& trace) override {
    const std::int64_t millis =
        startMillis_ +
        std::chrono::duration_cast<std::chrono::milliseconds>(trace.time() - start_).count();
    conceptualizer_.conceptualize(trace, millis);
    log_.record(trace, millis);
    current.clear();
    for (const bt::TickRecord& r : trace.records()) {
      const bool leaf = r.kind == bt::NodeKind::Action || r.kind == bt::NodeKind::Condition;
      if (leaf && r.status == bt::Status::Running) current = r.node->name();
    }
    if (current.empty() && !trace.records().empty()) current = trace.records().back().node->name();
  }
  /// A cancellation (or a run ended from outside a tick) halted the running nodes: their halt
  /// events go to the store like a tick's (the abstraction only runs for successful tasks).
  void onHalt(const bt::TickTrace& trace) override {
    conceptualizer_.conceptualize(
        trace,
        startMillis_ +
            std::chrono::duration_cast<std::chrono::milliseconds>(trace.time() - start_).count());
  }
  std::string current;

 private:
  Conceptualizer& conceptualizer_;
  TickLog& log_;
  bt::Clock::TimePoint start_;
  std::int64_t startMillis_;
};

}  // namespace

Executor::Outcome Executor::tick(Pulled& task, bt::Tree& tree, Conceptualizer& conceptualizer,
                                 TickLog& log, std::string& message) {
  const bt::Clock& clock = tree.clock();
  const auto period = std::chrono::nanoseconds(
      std::llround(1e9 / (task.description.tickRate > 0 ? task.description.tickRate : 1.0)));
  const bt::Clock::TimePoint start = clock.now();
  const auto wallStart = std::chrono::steady_clock::now();
  TickRecorder recorder(conceptualizer, log, start, wallNow());
  tree.setObserver(&recorder);
  for (std::uint64_t k = 0;; ++k) {
    const bt::Clock::TimePoint due = start + k * period;
    if (k > 0 && environment_ != nullptr) {
      try {
        environment_->advance(period);
      } catch (const std::exception& e) {
        tree.halt();
        message = std::string("environment: ") + e.what();
        return Outcome::Failed;
      }
    }
    if (options_.virtualClock != nullptr) {
      if (options_.pace > 0) {
        const auto wallDue =
            wallStart + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                            (due - start) / options_.pace);
        std::unique_lock lock(mutex_);
        wake_.wait_until(lock, wallDue, [&] { return cancelCurrent_.load() || stopping_.load(); });
      }
      if (options_.virtualClock->now() < due) options_.virtualClock->set(due);
    } else {
      std::unique_lock lock(mutex_);
      wake_.wait_until(lock, due, [&] { return cancelCurrent_.load() || stopping_.load(); });
    }
    if (cancelCurrent_ || stopping_) {
      tree.halt();
      message = stopping_ ? "the executor stopped" : "cancelled";
      return Outcome::Cancelled;
    }
    if (options_.maxTicksPerTask != 0 && k >= options_.maxTicksPerTask) {
      tree.halt();
      message = "no result after " + std::to_string(k) + " ticks";
      return Outcome::Failed;
    }
    bt::Status status;
    const auto began = std::chrono::steady_clock::now();
    try {
      status = tree.tick();
    } catch (const std::exception& e) {
      message = std::string("tick failed: ") + e.what();
      return Outcome::Failed;
    }
    if (options_.tickTimer) options_.tickTimer(std::chrono::steady_clock::now() - began);
    {
      std::lock_guard lock(mutex_);
      live_ = LiveTask{task.id, tree.tickCount(), status, recorder.current};
    }
    emit({TaskEvent::Kind::Tick, task.id, task::TaskState::Executing, tree.tickCount() - 1, status,
          recorder.current});
    if (status == bt::Status::Success) return Outcome::Succeeded;
    if (status == bt::Status::Failure) {
      message = "the root node returned Failure";
      return Outcome::Failed;
    }
  }
}

void Executor::finish(Pulled& task, Outcome outcome, const std::string& message,
                      const task::TripleSet* experience) {
  const task::TaskState state = outcome == Outcome::Succeeded ? task::TaskState::Succeeded
                                : outcome == Outcome::Failed  ? task::TaskState::Failed
                                                              : task::TaskState::Cancelled;
  write([&](storage::WriteTxn& txn) {
    const TermId g = txn.intern(Term::iri(task.graph));
    const TermId t = txn.intern(Term::iri(task.iri));
    const TermId p = txn.intern(Term::iri(vocab_.kgs("hasTaskState")));
    storage::QuadPattern old;
    old.s = t;
    old.p = p;
    old.g = g;
    std::vector<storage::Quad> stale;
    auto cursor = txn.scan(old);
    for (storage::Quad q; cursor.next(q);) stale.push_back(q);
    for (const storage::Quad& q : stale) txn.erase(q);
    txn.insert({t, p, txn.intern(Term::iri(vocab_.state(state))), g});
    txn.insert({t, txn.intern(Term::iri(Vocabulary::sem("hasEndTimeStamp"))),
                txn.intern(Term::literal(dateTimeLexical(wallNow()), Vocabulary::xsd("dateTime"))),
                g});
    if (!message.empty())
      txn.insert({t, txn.intern(Term::iri(Vocabulary::rdfs("comment"))),
                  txn.intern(Term::literal(message)), g});
    if (experience != nullptr) {
      unionIntoKnowledgeBase(txn, *experience, vocab_.knowledgeGraph(task.id));
      if (!options_.retainRawTicks)
        txn.clearGraph(txn.intern(Term::iri(vocab_.historyGraph(task.id))), true);
    }
  });
  {
    std::lock_guard lock(mutex_);
    live_.reset();
    cancelCurrent_ = false;
  }
  TaskEvent event{TaskEvent::Kind::State, task.id, state};
  event.message = message;
  emit(event);
}

// ------------------------------------------------------------------- the thread

bool Executor::anyTaskIn(task::TaskState state) const {
  auto snap = store_.read();
  auto stateP = snap.lookup(Term::iri(vocab_.kgs("hasTaskState")));
  auto value = snap.lookup(Term::iri(vocab_.state(state)));
  return stateP && value && snap.count({.p = *stateP, .o = *value, .namedGraphsOnly = true}, 1) > 0;
}

void Executor::failInterrupted() {
  if (!anyTaskIn(task::TaskState::Executing)) return;
  write([&](storage::WriteTxn& txn) {
    auto stateP = txn.lookup(Term::iri(vocab_.kgs("hasTaskState")));
    auto executing = txn.lookup(Term::iri(vocab_.state(task::TaskState::Executing)));
    if (!stateP || !executing) return;
    std::vector<storage::Quad> stale;
    auto cursor = txn.scan({.p = *stateP, .o = *executing, .namedGraphsOnly = true});
    for (storage::Quad q; cursor.next(q);) stale.push_back(q);
    for (const storage::Quad& q : stale) {
      txn.erase(q);
      txn.insert({q.s, q.p, txn.intern(Term::iri(vocab_.state(task::TaskState::Failed))), q.g});
      txn.insert({q.s, txn.intern(Term::iri(Vocabulary::rdfs("comment"))),
                  txn.intern(Term::literal("interrupted: the executor restarted")), q.g});
    }
  });
}

bool Executor::start() {
  if (thread_.joinable()) return false;
  stopping_ = false;
  failInterrupted();
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "rkg-executor");
    while (!stopping_) {
      bool ran = false;
      try {
        ran = runNext();
      } catch (const std::exception&) {
        ran = false;  // a store failure: retry after the poll interval
      }
      if (ran) continue;
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, options_.pollInterval, [&] { return woken_ || stopping_.load(); });
      woken_ = false;
    }
  });
  const bool paced = options_.virtualClock == nullptr || options_.pace > 0;
  return paced && options_.realtimePriority > 0 &&
         storage::setRealtimePriority(thread_.native_handle(), options_.realtimePriority);
}

void Executor::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Executor::wake() {
  {
    std::lock_guard lock(mutex_);
    woken_ = true;
  }
  wake_.notify_all();
}

bool Executor::requestCancel(std::string_view taskId) {
  {
    std::lock_guard lock(mutex_);
    if (live_ && live_->taskId == taskId) {
      cancelCurrent_ = true;
    } else {
      cancelRequests_.emplace(taskId);
      return false;
    }
  }
  wake_.notify_all();
  return true;
}

std::optional<LiveTask> Executor::live(std::string_view taskId) const {
  std::lock_guard lock(mutex_);
  if (live_ && live_->taskId == taskId) return live_;
  return std::nullopt;
}

std::optional<LiveTask> Executor::current() const {
  std::lock_guard lock(mutex_);
  return live_;
}

void Executor::write(const storage::WriterQueue::Write& fn) {
  if (options_.writerQueue != nullptr) {
    options_.writerQueue->run(fn);
    return;
  }
  auto txn = store_.write();
  fn(txn);
  txn.commit();
}

void Executor::emit(const TaskEvent& event) {
  if (listener_) listener_(event);
}

std::int64_t Executor::wallNow() const {
  if (options_.wallMillis) return options_.wallMillis();
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string TaskEvent::toJson() const {
  nlohmann::json j;
  j["task"] = taskId;
  j["kind"] = kind == Kind::State ? "state" : "tick";
  j["state"] = std::string(task::toString(state));
  if (kind == Kind::Tick) {
    j["tick"] = tick;
    j["status"] = std::string(bt::toString(rootStatus));
    j["currentNode"] = currentNode;
  }
  if (!message.empty()) j["message"] = message;
  return j.dump();
}

}  // namespace rkg::executor
