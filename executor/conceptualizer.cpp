// SPDX-License-Identifier: MIT
// Tick traces to tick-instance events (kgs:hasStatus, kgs:nextEvent, kgs:hasConcurrentEvent,
// sem:hasSubEvent, timestamps, actor, place), one batch per tick.
#include "executor/conceptualizer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace rkg::executor {

using storage::Term;

namespace {
constexpr std::string_view kSem = "http://semanticweb.cs.vu.nl/2009/11/sem/";
std::string sem(std::string_view local) { return std::string(kSem) + std::string(local); }
}  // namespace

std::string tickInstanceIri(const std::string& nodeIri, std::uint64_t tick) {
  return nodeIri + "_t" + std::to_string(tick);
}

std::string haltInstanceIri(const std::string& nodeIri, std::uint64_t tick) {
  return nodeIri + "_h" + std::to_string(tick);
}

std::string dateTimeLexical(std::int64_t epochMillis) {
  std::int64_t secs = epochMillis >= 0 ? epochMillis / 1000 : (epochMillis - 999) / 1000;
  int millis = static_cast<int>(epochMillis - secs * 1000);
  std::time_t t = static_cast<std::time_t>(secs);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, millis);
  return buf;
}

Conceptualizer::Conceptualizer(ConceptualizerSetup setup, EventWriter& writer)
    : shared_(std::make_shared<SharedTerms>()), setup_(std::move(setup)), writer_(writer) {
  auto& t = shared_->terms;
  t.push_back(Term::iri(setup_.historyGraph));
  t.push_back(Term::iri("http://www.w3.org/1999/02/22-rdf-syntax-ns#type"));
  t.push_back(Term::iri(setup_.kgs + "hasStatus"));
  t.push_back(Term::iri(setup_.kgs + "nextEvent"));
  t.push_back(Term::iri(setup_.kgs + "hasConcurrentEvent"));
  t.push_back(Term::iri(setup_.kgs + "tickIndex"));
  t.push_back(Term::iri(sem("hasTimeStamp")));
  t.push_back(Term::iri(sem("hasActor")));
  t.push_back(Term::iri(sem("hasPlace")));
  t.push_back(Term::iri(sem("hasSubEvent")));
  t.push_back(Term::iri(setup_.revt + "Success"));
  t.push_back(Term::iri(setup_.revt + "Running"));
  t.push_back(Term::iri(setup_.revt + "Failure"));
  t.push_back(Term::iri(setup_.revt + "Halted"));
  t.push_back(Term::iri(setup_.kgs + "haltedBy"));
  t.push_back(Term::iri(setup_.actor.empty() ? std::string("urn:rkg:none") : setup_.actor));
  t.push_back(Term::iri(setup_.place.empty() ? std::string("urn:rkg:none") : setup_.place));
  for (std::size_t i = 0; i < setup_.nodeIris.size(); ++i) {
    t.push_back(Term::iri(setup_.nodeIris[i]));
    t.push_back(Term::iri(i < setup_.nodeClasses.size() ? setup_.nodeClasses[i]
                                                        : setup_.kgs + "BtreeNodeEvent"));
  }
}

void Conceptualizer::conceptualize(const bt::TickTrace& trace, std::int64_t epochMillis) {
  const auto records = trace.records();
  const auto halts = trace.halts();
  if (records.empty() && halts.empty()) return;
  EventBatch batch;
  batch.shared = shared_;
  batch.tick = trace.tickIndex();
  batch.local.reserve(records.size() + halts.size() + 2);
  batch.triples.reserve(records.size() * 9 + halts.size() * 8);
  const EventBatch::Ref stamp = batch.addLocal(
      Term::literal(dateTimeLexical(epochMillis), "http://www.w3.org/2001/XMLSchema#dateTime"));
  const EventBatch::Ref index = batch.addLocal(
      Term::literal(std::to_string(trace.tickIndex()), "http://www.w3.org/2001/XMLSchema#integer"));
  const std::string tickSuffix = "_t" + std::to_string(trace.tickIndex());
  const std::string haltSuffix = "_h" + std::to_string(trace.tickIndex());

  // The triples every event of the tick has; returns the event's reference.
  auto event = [&](bt::NodeId nodeId, const std::string& suffix, EventBatch::Ref status) {
    const auto node = static_cast<EventBatch::Ref>(kFirstNode + 2 * nodeId);
    const EventBatch::Ref inst = batch.addLocal(Term::iri(setup_.nodeIris[nodeId] + suffix));
    batch.triples.push_back({inst, kType, node + 1});
    batch.triples.push_back({inst, kHasStatus, status});
    batch.triples.push_back({inst, kTickIndex, index});
    batch.triples.push_back({inst, kTimeStamp, stamp});
    if (!setup_.actor.empty()) batch.triples.push_back({inst, kActorP, kActor});
    if (!setup_.place.empty()) batch.triples.push_back({inst, kPlaceP, kPlace});
    batch.triples.push_back({node, kSubEvent, inst});
    return inst;
  };

  instances_.resize(records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    const bt::TickRecord& r = records[i];
    instances_[i] = event(r.nodeId, tickSuffix,
                          r.status == bt::Status::Success   ? kSuccess
                          : r.status == bt::Status::Failure ? kFailure
                                                            : kRunning);
  }
  for (const bt::HaltRecord& h : halts) {
    const EventBatch::Ref inst = event(h.nodeId, haltSuffix, kHalted);
    if (h.by != bt::kNoRecord) batch.triples.push_back({inst, kHaltedBy, instances_[h.by]});
  }
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto ri = static_cast<bt::RecordIndex>(i);
    bt::RecordIndex next = trace.routedNext(ri);
    if (next != bt::kNoRecord)
      batch.triples.push_back({instances_[i], kNextEvent, instances_[next]});
    bt::RecordIndex parent = trace.concurrentParent(ri);
    if (parent != bt::kNoRecord)
      batch.triples.push_back({instances_[parent], kConcurrent, instances_[i]});
  }
  if (!trace.isCancellation()) ++ticks_;
  events_ += records.size() + halts.size();
  quads_ += batch.triples.size();
  batch.created = std::chrono::steady_clock::now();
  writer_.submit(std::move(batch));
}

}  // namespace rkg::executor
