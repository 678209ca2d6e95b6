// SPDX-License-Identifier: MIT
// Collapsing tick instances into the abstract view, and adding it to the knowledge base.
#include "executor/abstraction.h"

#include "executor/conceptualizer.h"

namespace rkg::executor {

using task::Vocabulary;

void TickLog::record(const bt::TickTrace& trace, std::int64_t epochMillis) {
  if (trace.isCancellation()) return;
  const auto records = trace.records();
  scratch_.clear();
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto ri = static_cast<bt::RecordIndex>(i);
    NodeTick n;
    n.node = records[i].nodeId;
    n.status = records[i].status;
    if (bt::RecordIndex next = trace.routedNext(ri); next != bt::kNoRecord)
      n.next = records[next].nodeId;
    if (bt::RecordIndex p = trace.concurrentParent(ri); p != bt::kNoRecord)
      n.concurrentParent = records[p].nodeId;
    scratch_.push_back(n);
  }
  for (const bt::HaltRecord& h : trace.halts()) {
    NodeTick n;
    n.node = h.nodeId;
    n.halted = true;
    if (h.by != bt::kNoRecord) n.haltedBy = records[h.by].nodeId;
    scratch_.push_back(n);
  }
  ++ticks_;
  if (!runs_.empty() && runs_.back().nodes == scratch_) {
    Run& run = runs_.back();
    run.lastTick = trace.tickIndex();
    run.lastMillis = epochMillis;
    ++run.ticks;
    return;
  }
  runs_.push_back({trace.tickIndex(), trace.tickIndex(), epochMillis, epochMillis, 1, scratch_});
}

task::TripleSet abstractExperience(const task::TaskDescription& task, const TreeNodes& nodes,
                                   const TickLog& log, const task::TaskGraphCodec& codec) {
  const Vocabulary& v = codec.vocabulary();
  task::TaskDescription succeeded = task;
  succeeded.state = v.state(task::TaskState::Succeeded);
  task::TripleSet out = codec.toRdf(succeeded);
  const std::string type = Vocabulary::rdf("type");
  const std::string xsd = std::string(task::kXsd);
  for (const TickLog::Run& run : log.runs()) {
    auto inst = [&](bt::NodeId n) { return tickInstanceIri(nodes.iris[n], run.firstTick); };
    for (const TickLog::NodeTick& n : run.nodes) {
      const std::string i =
          n.halted ? haltInstanceIri(nodes.iris[n.node], run.firstTick) : inst(n.node);
      out.addIri(nodes.iris[n.node], Vocabulary::sem("hasSubEvent"), i);
      out.addIri(i, type, nodes.classes[n.node]);
      out.addIri(i, v.kgs("hasStatus"),
                 v.revt(n.halted                          ? "Halted"
                        : n.status == bt::Status::Success ? "Success"
                        : n.status == bt::Status::Failure ? "Failure"
                                                          : "Running"));
      if (n.haltedBy != bt::kNoNode) out.addIri(i, v.kgs("haltedBy"), inst(n.haltedBy));
      out.addLiteral(i, v.kgs("tickIndex"), std::to_string(run.firstTick), xsd + "integer");
      out.addLiteral(i, Vocabulary::sem("hasTimeStamp"), dateTimeLexical(run.firstMillis),
                     xsd + "dateTime");
      out.addLiteral(i, v.kgs("repeatCount"), std::to_string(run.ticks), xsd + "integer");
      if (run.ticks > 1)
        out.addLiteral(i, Vocabulary::sem("hasEndTimeStamp"), dateTimeLexical(run.lastMillis),
                       xsd + "dateTime");
      if (!task.actor.empty()) out.addIri(i, Vocabulary::sem("hasActor"), task.actor);
      if (!task.place.empty()) out.addIri(i, Vocabulary::sem("hasPlace"), task.place);
      if (n.next != bt::kNoNode) out.addIri(i, v.kgs("nextEvent"), inst(n.next));
      if (n.concurrentParent != bt::kNoNode)
        out.addIri(inst(n.concurrentParent), v.kgs("hasConcurrentEvent"), i);
    }
  }
  return out;
}

std::uint64_t unionIntoKnowledgeBase(storage::WriteTxn& txn, const task::TripleSet& experience,
                                     const std::string& graph) {
  const storage::TermId g = txn.intern(storage::Term::iri(graph));
  txn.createGraph(g);
  std::uint64_t added = 0;
  for (const task::Triple& t : experience.triples())
    added += txn.insert({txn.intern(t.s), txn.intern(t.p), txn.intern(t.o), g}) ? 1 : 0;
  return added;
}

}  // namespace rkg::executor
