// SPDX-License-Identifier: MIT
// The task service: validated submissions stored as task graphs, task summaries read from
// the store (overlaid with the executor's live view), cancellation, event subscriptions.
#include "executor/task_service.h"

#include <nlohmann/json.hpp>

#include "executor/task/json_task.h"

namespace rkg::executor {

using storage::Term;
using storage::TermId;
using task::TaskGraphError;
using task::Vocabulary;
using Kind = TaskErrorKind;

struct TaskService::Subscribers {
  std::mutex mutex;
  std::uint64_t next = 0;
  std::multimap<std::string, std::pair<std::uint64_t, std::function<void(const TaskEvent&)>>,
                std::less<>>
      byTask;
};

namespace {

bool validId(std::string_view id) {
  if (id.empty() || id.size() > 128) return false;
  for (char c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}

std::optional<Term> objectOf(const storage::Snapshot& snap, TermId s, const std::string& p,
                             TermId g) {
  auto pid = snap.lookup(Term::iri(p));
  if (!pid) return std::nullopt;
  storage::QuadPattern pattern;
  pattern.s = s;
  pattern.p = *pid;
  pattern.g = g;
  auto cursor = snap.scan(pattern);
  storage::Quad q;
  if (!cursor.next(q)) return std::nullopt;
  return snap.decode(q.o);
}

/// The task of task graph `<graphs>task/<id>`: (task, graph) ids, if there is one.
std::optional<std::pair<TermId, TermId>> findTask(const storage::Snapshot& snap,
                                                  const task::Vocabulary& v, std::string_view id) {
  auto g = snap.lookup(Term::iri(v.taskGraph(id)));
  auto type = snap.lookup(Term::iri(Vocabulary::rdf("type")));
  auto cls = snap.lookup(Term::iri(v.kgs("Task")));
  if (!g || !type || !cls || !snap.graphExists(*g)) return std::nullopt;
  auto cursor = snap.scan({.p = *type, .o = *cls, .g = *g});
  storage::Quad q;
  if (!cursor.next(q)) return std::nullopt;
  return std::make_pair(q.s, *g);
}

}  // namespace

TaskService::TaskService(storage::QuadStore& store, Executor& executor)
    : store_(store),
      executor_(executor),
      codec_(executor.vocabulary(), &executor.registry()),
      subscribers_(std::make_shared<Subscribers>()) {
  std::weak_ptr<Subscribers> weak = subscribers_;
  executor_.setListener([weak](const TaskEvent& event) {
    auto subs = weak.lock();
    if (!subs) return;
    std::vector<std::function<void(const TaskEvent&)>> callbacks;
    {
      std::lock_guard lock(subs->mutex);
      auto [lo, hi] = subs->byTask.equal_range(event.taskId);
      for (auto it = lo; it != hi; ++it) callbacks.push_back(it->second.second);
    }
    for (const auto& cb : callbacks) cb(event);
  });
}

TaskService::~TaskService() = default;

// ------------------------------------------------------------------ submission

void TaskService::validate(const task::TaskDescription& description) const {
  if (!validId(description.id()))
    throw TaskError(Kind::Invalid, description.iri +
                                       ": the task's local name must be a task id "
                                       "([A-Za-z0-9_.-]+)");
  if (!description.tree) return;  // specified from the knowledge base when it runs
  // The limits first (iteratively), then unknown types and parameters, named by the node's
  // IRI; then everything else the registry checks (children counts, parameter values and
  // ranges, duplicate names), named by its node path.
  const bt::NodeRegistry& registry = executor_.registry();
  try {
    bt::checkLimits(*description.tree, registry.limits());
  } catch (const bt::TreeLimitExceeded& e) {
    throw TaskError(Kind::Invalid, description.iri + ": " + e.what());
  }
  auto walk = [&](auto& self, const bt::NodeSpec& n) -> void {
    const std::string iri = n.name.empty() ? description.iri : codec_.nodeIri(description, n.name);
    const bt::NodeType* type = registry.find(n.type);
    if (type == nullptr)
      throw TaskError(Kind::Invalid, iri + ": unknown node type \"" + n.type + "\"");
    if (type->parameters) {
      for (const auto& [key, value] : n.params.entries()) {
        if (type->parameter(key) == nullptr)
          throw TaskError(Kind::Invalid,
                          iri + ": unknown parameter \"" + key + "\" for node type " + n.type);
      }
    }
    for (const bt::NodeSpec& c : n.children) self(self, c);
  };
  walk(walk, *description.tree);
  try {
    registry.build(*description.tree);
  } catch (const bt::BtError& e) {
    throw TaskError(Kind::Invalid, description.iri + ": invalid tree: " + e.what());
  }
}

std::string TaskService::nextId() {
  if (counter_ == 0) {  // continue after the highest task_<n> in the store
    auto snap = store_.read();
    auto type = snap.lookup(Term::iri(Vocabulary::rdf("type")));
    auto cls = snap.lookup(Term::iri(codec_.vocabulary().kgs("Task")));
    if (type && cls) {
      storage::QuadPattern pattern;
      pattern.p = *type;
      pattern.o = *cls;
      auto cursor = snap.scan(pattern);
      for (storage::Quad q; cursor.next(q);) {
        std::string id(task::localName(snap.decode(q.s).value));
        if (id.starts_with("task_") && id.size() > 5 &&
            id.find_first_not_of("0123456789", 5) == std::string::npos)
          counter_ = std::max<std::uint64_t>(counter_, std::stoull(id.substr(5)));
      }
    }
  }
  return "task_" + std::to_string(++counter_);
}

TaskSummary TaskService::submitJson(std::string_view body) {
  std::lock_guard lock(submitMutex_);
  std::string id = task::requestedJsonId(body);
  if (!id.empty() && !validId(id))
    throw TaskError(Kind::Invalid, "$.id: \"" + id + "\" is not a task id");
  if (id.empty()) id = nextId();
  task::TaskDescription description;
  task::TripleSet triples;
  try {
    description = task::parseJsonTask(body, codec_.vocabulary(), id, &executor_.registry());
    description.state = codec_.vocabulary().state(task::TaskState::Queued);
  } catch (const TaskGraphError& e) {
    throw TaskError(Kind::Invalid, e.what());
  }
  SubmitSpecification spec = specifyIfNeeded(description, "$.context");
  try {
    validate(description);
    triples = codec_.toRdf(description);
  } catch (const TaskGraphError& e) {
    throw TaskError(Kind::Invalid, e.what());
  }
  for (const task::Triple& t : spec.triples.triples()) triples.add(t);
  TaskSummary summary = store(std::move(triples), description);
  summary.specification = std::move(spec.json);
  return summary;
}

SubmitSpecification TaskService::specifyIfNeeded(task::TaskDescription& description,
                                                 const std::string& contextPath) const {
  if (description.tree || !specifier_) return {};
  if (description.contextLabel.empty())
    throw TaskError(Kind::Invalid, contextPath +
                                       ": the task has neither a tree nor a context to "
                                       "specify one from");
  SubmitSpecification spec;
  try {
    spec = specifier_(description, store_.read());
  } catch (const std::exception& e) {
    throw TaskError(Kind::Invalid, contextPath + ": cannot specify \"" + description.contextLabel +
                                       "\": " + e.what());
  }
  if (!spec.found || !description.tree)
    throw TaskError(Kind::Invalid,
                    contextPath + ": cannot specify \"" + description.contextLabel +
                        "\": " + (spec.reason.empty() ? "nothing found" : spec.reason));
  return spec;
}

TaskSummary TaskService::submitRdf(std::string_view text, storage::RdfSyntax syntax) {
  std::lock_guard lock(submitMutex_);
  task::TripleSet triples;
  storage::ParseOptions options;
  options.syntax = syntax;
  // Blank-node labels scoped to this submission.
  options.blankPrefix =
      "sub" + std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()) + "_";
  try {
    storage::parseString(text, options,
                         [&](const storage::TermView& s, const storage::TermView& p,
                             const storage::TermView& o, const storage::TermView&) {
                           triples.add(Term::fromView(s), Term::fromView(p), Term::fromView(o));
                         });
  } catch (const storage::SyntaxError& e) {
    throw TaskError(Kind::Invalid, "line " + std::to_string(e.line) + ", column " +
                                       std::to_string(e.column) + ": " + e.what());
  }
  task::TaskDescription description;
  try {
    description = codec_.fromRdf(triples);
  } catch (const TaskGraphError& e) {
    throw TaskError(Kind::Invalid, e.what());
  }
  const bool hadTree = description.tree.has_value();
  SubmitSpecification spec = specifyIfNeeded(description, description.iri);
  validate(description);
  if (!hadTree && description.tree) {
    // The specified tree and the explanation join the submitted statements.
    task::TaskDescription written = description;
    written.state.clear();
    const task::TripleSet tree = codec_.toRdf(written);
    for (const task::Triple& t : tree.triples()) triples.add(t);
    for (const task::Triple& t : spec.triples.triples()) triples.add(t);
  }
  TaskSummary summary = store(std::move(triples), description);
  summary.specification = std::move(spec.json);
  return summary;
}

TaskSummary TaskService::submit(std::string_view body, std::string_view mediaType) {
  std::string_view base = mediaType.substr(0, mediaType.find(';'));
  while (!base.empty() && base.back() == ' ') base.remove_suffix(1);
  if (base == "application/json" || base.empty()) return submitJson(body);
  if (auto syntax = storage::syntaxFromMediaType(base)) return submitRdf(body, *syntax);
  throw TaskError(Kind::Invalid, "unsupported media type \"" + std::string(base) +
                                     "\" (application/json, text/turtle, application/trig)");
}

TaskSummary TaskService::store(task::TripleSet triples, const task::TaskDescription& description) {
  const Vocabulary& v = codec_.vocabulary();
  const std::string id = description.id();
  const std::string graph = v.taskGraph(id);
  const std::string stateP = v.kgs("hasTaskState");
  executor_.write([&](storage::WriteTxn& txn) {
    if (auto g = txn.lookup(Term::iri(graph)); g && txn.graphExists(*g))
      throw TaskError(Kind::Conflict, "task " + id + " exists already");
    const TermId g = txn.intern(Term::iri(graph));
    txn.createGraph(g);
    const Term task = Term::iri(description.iri);
    for (const task::Triple& t : triples.triples()) {
      if (t.s == task && t.p.value == stateP) continue;  // every submission starts Queued
      txn.insert({txn.intern(t.s), txn.intern(t.p), txn.intern(t.o), g});
    }
    const TermId s = txn.intern(task);
    txn.insert({s, txn.intern(Term::iri(stateP)),
                txn.intern(Term::iri(v.state(task::TaskState::Queued))), g});
    txn.insert({s, txn.intern(Term::iri(Vocabulary::sem("hasTimeStamp"))),
                txn.intern(Term::literal(
                    dateTimeLexical(std::chrono::duration_cast<std::chrono::milliseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count()),
                    Vocabulary::xsd("dateTime"))),
                g});
  });
  executor_.wake();
  return get(id);
}

// ------------------------------------------------------------------ reading

TaskSummary TaskService::summarize(const storage::Snapshot& snap, const std::string& taskIri,
                                   TermId graph) const {
  const Vocabulary& v = codec_.vocabulary();
  TaskSummary out;
  out.iri = taskIri;
  out.id = std::string(task::localName(taskIri));
  out.taskGraph = snap.decode(graph).value;
  out.historyGraph = v.historyGraph(out.id);
  const TermId t = *snap.lookup(Term::iri(taskIri));
  if (auto s = objectOf(snap, t, v.kgs("hasTaskState"), graph))
    out.state = task::parseTaskState(task::localName(s->value));
  if (auto ctx = objectOf(snap, t, v.kgs("hasContext"), graph))
    if (auto id = snap.lookup(*ctx))
      if (auto label = objectOf(snap, *id, Vocabulary::rdfs("label"), graph))
        out.context = label->value;
  if (auto b = objectOf(snap, t, Vocabulary::sem("hasBeginTimeStamp"), graph)) out.begin = b->value;
  if (auto e = objectOf(snap, t, Vocabulary::sem("hasEndTimeStamp"), graph)) out.end = e->value;
  if (auto m = objectOf(snap, t, Vocabulary::rdfs("comment"), graph)) out.message = m->value;
  if (auto hist = snap.lookup(Term::iri(out.historyGraph))) {
    if (auto root = objectOf(snap, t, v.kgs("hasRootNode"), graph)) {
      auto rootId = snap.lookup(*root);
      auto sub = snap.lookup(Term::iri(Vocabulary::sem("hasSubEvent")));
      if (rootId && sub) {
        storage::QuadPattern p;
        p.s = *rootId;
        p.p = *sub;
        p.g = *hist;
        out.ticks = snap.count(p);
        // A halt event of the root (a cancelled run) is a sub-event but not a tick.
        auto statusP = snap.lookup(Term::iri(v.kgs("hasStatus")));
        auto halted = snap.lookup(Term::iri(v.revt("Halted")));
        if (statusP && halted) {
          storage::QuadPattern h;
          h.p = *statusP;
          h.o = *halted;
          h.g = *hist;
          auto cursor = snap.scan(h);
          storage::Quad q;
          while (cursor.next(q)) {
            storage::QuadPattern link = p;
            link.o = q.s;
            if (out.ticks > 0 && snap.count(link, 1) > 0) --out.ticks;
          }
        }
      }
    }
    if (auto status = snap.lookup(Term::iri(v.kgs("hasStatus")))) {
      storage::QuadPattern p;
      p.p = *status;
      p.g = *hist;
      out.events = snap.count(p);
    }
  }
  if (auto kb = snap.lookup(Term::iri(v.knowledgeGraph(out.id))); kb && snap.graphExists(*kb))
    out.knowledgeGraph = v.knowledgeGraph(out.id);
  if (auto live = executor_.live(out.id)) {
    out.ticks = std::max(out.ticks, live->ticks);
    out.currentNode = live->currentNode;
    out.rootStatus = std::string(bt::toString(live->rootStatus));
  }
  return out;
}

std::vector<TaskSummary> TaskService::list() const {
  auto snap = store_.read();
  auto type = snap.lookup(Term::iri(Vocabulary::rdf("type")));
  auto cls = snap.lookup(Term::iri(codec_.vocabulary().kgs("Task")));
  std::vector<storage::Quad> quads;
  if (type && cls) {
    storage::QuadPattern pattern;
    pattern.p = *type;
    pattern.o = *cls;
    pattern.namedGraphsOnly = true;
    auto cursor = snap.scan(pattern);
    for (storage::Quad q; cursor.next(q);) {
      // Task graphs only: the knowledge base holds copies of succeeded tasks.
      if (snap.decode(q.g).value.starts_with(codec_.vocabulary().knowledgePrefix())) continue;
      quads.push_back(q);
    }
  }
  std::sort(quads.begin(), quads.end(),
            [](const storage::Quad& a, const storage::Quad& b) { return a.g < b.g; });
  std::vector<TaskSummary> out;
  for (const storage::Quad& q : quads) out.push_back(summarize(snap, snap.decode(q.s).value, q.g));
  return out;
}

TaskSummary TaskService::get(std::string_view id) const {
  if (!validId(id)) throw TaskError(Kind::NotFound, "no task " + std::string(id));
  auto snap = store_.read();
  auto found = findTask(snap, codec_.vocabulary(), id);
  if (!found) throw TaskError(Kind::NotFound, "no task " + std::string(id));
  return summarize(snap, snap.decode(found->first).value, found->second);
}

TaskSummary TaskService::cancel(std::string_view id) {
  const Vocabulary& v = codec_.vocabulary();
  get(id);  // NotFound
  std::optional<task::TaskState> state;
  executor_.write([&](storage::WriteTxn& txn) {
    state.reset();  // a replay starts over
    auto found = findTask(txn, v, id);
    if (!found) throw TaskError(Kind::NotFound, "no task " + std::string(id));
    const auto [t, g] = *found;
    const TermId p = txn.intern(Term::iri(v.kgs("hasTaskState")));
    storage::QuadPattern pattern;
    pattern.s = t;
    pattern.p = p;
    pattern.g = g;
    std::vector<storage::Quad> current;
    auto cursor = txn.scan(pattern);
    for (storage::Quad q; cursor.next(q);) current.push_back(q);
    if (!current.empty())
      state = task::parseTaskState(task::localName(txn.decode(current[0].o).value));
    if (state == task::TaskState::Queued) {
      for (const storage::Quad& q : current) txn.erase(q);
      txn.insert({t, p, txn.intern(Term::iri(v.state(task::TaskState::Cancelled))), g});
      txn.insert({t, txn.intern(Term::iri(Vocabulary::rdfs("comment"))),
                  txn.intern(Term::literal("cancelled before it ran")), g});
    }
  });
  if (state == task::TaskState::Queued) {
    TaskEvent event{TaskEvent::Kind::State, std::string(id), task::TaskState::Cancelled};
    std::vector<std::function<void(const TaskEvent&)>> callbacks;
    {
      std::lock_guard lock(subscribers_->mutex);
      auto [lo, hi] = subscribers_->byTask.equal_range(id);
      for (auto it = lo; it != hi; ++it) callbacks.push_back(it->second.second);
    }
    for (const auto& cb : callbacks) cb(event);
  } else if (state == task::TaskState::Executing) {
    executor_.requestCancel(id);
  } else {
    throw TaskError(Kind::Conflict,
                    "task " + std::string(id) + " is " +
                        (state ? std::string(task::toString(*state)) : "in no state") +
                        ", it cannot be cancelled");
  }
  return get(id);
}

Subscription TaskService::subscribe(std::string_view id,
                                    std::function<void(const TaskEvent&)> callback) {
  get(id);  // NotFound
  std::uint64_t token;
  {
    std::lock_guard lock(subscribers_->mutex);
    token = ++subscribers_->next;
    subscribers_->byTask.emplace(std::string(id), std::make_pair(token, std::move(callback)));
  }
  std::weak_ptr<Subscribers> weak = subscribers_;
  return Subscription([weak, key = std::string(id), token] {
    auto subs = weak.lock();
    if (!subs) return;
    std::lock_guard lock(subs->mutex);
    auto [lo, hi] = subs->byTask.equal_range(key);
    for (auto it = lo; it != hi; ++it) {
      if (it->second.first == token) {
        subs->byTask.erase(it);
        return;
      }
    }
  });
}

void TaskEventQueue::push(const TaskEvent& event) {
  {
    std::lock_guard lock(mutex_);
    if (events_.size() >= capacity_) {
      auto tick = std::find_if(events_.begin(), events_.end(),
                               [](const TaskEvent& e) { return e.kind == TaskEvent::Kind::Tick; });
      if (tick != events_.end()) {
        events_.erase(tick);
        ++dropped_;
      } else if (event.kind == TaskEvent::Kind::Tick) {
        ++dropped_;
        return;
      }
    }
    events_.push_back(event);
  }
  ready_.notify_one();
}

std::optional<TaskEvent> TaskEventQueue::pop(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!ready_.wait_for(lock, timeout, [&] { return !events_.empty(); })) return std::nullopt;
  TaskEvent e = std::move(events_.front());
  events_.pop_front();
  return e;
}

std::uint64_t TaskEventQueue::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

std::string TaskSummary::toJson() const {
  nlohmann::json j;
  j["id"] = id;
  j["iri"] = iri;
  if (state) j["state"] = std::string(task::toString(*state));
  j["taskGraph"] = taskGraph;
  j["historyGraph"] = historyGraph;
  if (!knowledgeGraph.empty()) j["knowledgeGraph"] = knowledgeGraph;
  if (!context.empty()) j["context"] = context;
  j["ticks"] = ticks;
  j["events"] = events;
  if (!currentNode.empty()) j["currentNode"] = currentNode;
  if (!rootStatus.empty()) j["rootStatus"] = rootStatus;
  if (!begin.empty()) j["begin"] = begin;
  if (!end.empty()) j["end"] = end;
  if (!message.empty()) j["message"] = message;
  j["location"] = TaskService::location(id);
  if (!specification.empty()) {
    const nlohmann::json spec = nlohmann::json::parse(specification, nullptr, false);
    j["specification"] = spec.is_discarded() ? nlohmann::json(specification) : spec;
  }
  return j.dump();
}

}  // namespace rkg::executor
