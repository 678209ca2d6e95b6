// SPDX-License-Identifier: MIT
// Recording the tick trace, and its printed form.
#include "executor/bt/trace.h"

#include "executor/bt/node.h"

namespace rkg::executor::bt {
namespace {

char statusLetter(Status s) {
  switch (s) {
    case Status::Idle:
      return 'I';
    case Status::Running:
      return 'R';
    case Status::Success:
      return 'S';
    case Status::Failure:
      return 'F';
  }
  return '?';
}

void appendRecord(std::string& out, std::span<const TickRecord> records, RecordIndex i) {
  const TickRecord& r = records[i];
  out += r.node->name();
  out += '=';
  out += statusLetter(r.status);
  if (r.threw) out += '!';
  if (r.firstChild == kNoRecord) return;
  const char* separator = r.routing == Routing::Concurrent ? " | " : " > ";
  out += '{';
  for (RecordIndex c = r.firstChild; c != kNoRecord; c = records[c].nextSibling) {
    if (c != r.firstChild) out += separator;
    appendRecord(out, records, c);
  }
  out += '}';
}

}  // namespace

void TickTrace::begin(std::uint64_t tick, Clock::TimePoint time, bool cancellation) {
  tick_ = tick;
  time_ = time;
  cancellation_ = cancellation;
  current_ = kNoRecord;
  records_.clear();
  halts_.clear();
}

RecordIndex TickTrace::open(const Node& node) {
  const auto rec = static_cast<RecordIndex>(records_.size());
  TickRecord& r = records_.emplace_back();
  r.node = &node;
  r.tick = tick_;
  r.nodeId = node.id();
  r.parentId = node.parent() != nullptr ? node.parent()->id() : kNoNode;
  r.parent = current_;
  r.childIndex = node.childIndex();
  r.kind = node.kind();
  r.routing = node.routing();
  if (current_ != kNoRecord) {
    TickRecord& p = records_[current_];
    if (p.lastChild == kNoRecord) {
      p.firstChild = rec;
    } else {
      records_[p.lastChild].nextSibling = rec;
    }
    p.lastChild = rec;
    ++p.childCount;
  }
  current_ = rec;
  return rec;
}

void TickTrace::close(RecordIndex rec, Status status, bool threw) {
  TickRecord& r = records_[rec];
  r.status = status;
  r.threw = threw;
  current_ = r.parent;
}

void TickTrace::halted(const Node& node) { halts_.push_back({&node, node.id(), current_}); }

RecordIndex TickTrace::routedNext(RecordIndex i) const {
  const TickRecord& r = records_[i];
  if (r.parent == kNoRecord || records_[r.parent].routing != Routing::Sequential) return kNoRecord;
  return r.nextSibling;
}

RecordIndex TickTrace::concurrentParent(RecordIndex i) const {
  const TickRecord& r = records_[i];
  if (r.parent == kNoRecord || records_[r.parent].routing != Routing::Concurrent) return kNoRecord;
  return r.parent;
}

std::string TickTrace::toString() const {
  std::string out;
  if (!records_.empty()) appendRecord(out, records_, 0);
  if (!halts_.empty()) {
    if (!out.empty()) out += ' ';
    out += "halted[";
    for (std::size_t i = 0; i < halts_.size(); ++i) {
      if (i > 0) out += ", ";
      out += halts_[i].node->name();
    }
    out += ']';
  }
  return out;
}

}  // namespace rkg::executor::bt
