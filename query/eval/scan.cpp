// SPDX-License-Identifier: MIT
// Leaf operators: the empty BGP, VALUES, and BGPs as streaming nested index-loop scans.
#include <algorithm>

#include "query/eval/detail/operators.h"

namespace rkg::query::eval::detail {

void indent(std::string& out, int depth) { out.append(static_cast<std::size_t>(depth) * 2, ' '); }

void line(std::string& out, int depth, const std::string& text, double estimate) {
  indent(out, depth);
  out += text;
  out += "  [est ";
  out += std::to_string(static_cast<long long>(estimate));
  out += "]\n";
}

bool GraphSpec::inSet(TermId g) const {
  return !set || std::binary_search(set->begin(), set->end(), g);
}

std::string GraphSpec::describe() const {
  switch (kind) {
    case Kind::Store:
      return "default";
    case Kind::Union:
      return "union";
    case Kind::Set:
      return "from(" + std::to_string(set ? set->size() : 0) + ")";
    case Kind::Fixed:
      return "graph=" + std::to_string(id);
    case Kind::Var:
      return "graph=#" + std::to_string(slot) +
             (set ? " named(" + std::to_string(set->size()) + ")" : "");
    case Kind::Nothing:
      return "nothing";
  }
  return "";
}

// ---- Singleton / Empty ----

void SingletonOp::open(ExecContext&, const TermId* seed) {
  row_.assign(seed, seed + width);
  done_ = false;
}

bool SingletonOp::next(Batch& out) {
  out.clear();
  if (done_) return false;
  done_ = true;
  out.push(row_.data());
  return true;
}

void SingletonOp::explain(std::string& out, int depth) const { line(out, depth, "Singleton", 1); }

void EmptyOp::explain(std::string& out, int depth) const {
  line(out, depth, "Empty (" + why_ + ")", 0);
}

// ---- VALUES ----

void ValuesOp::open(ExecContext&, const TermId* seed) {
  seed_.assign(seed, seed + width);
  pos_ = 0;
}

bool ValuesOp::next(Batch& out) {
  out.clear();
  std::vector<TermId> r(width);
  while (pos_ < rows_.size() && !out.full()) {
    const auto& v = rows_[pos_++];
    bool ok = true;
    for (std::size_t i = 0; i < width && ok; ++i) {
      if (v[i] && seed_[i] && v[i] != seed_[i]) ok = false;
      r[i] = v[i] ? v[i] : seed_[i];
    }
    if (ok) out.push(r.data());
  }
  return !out.empty();
}

void ValuesOp::explain(std::string& out, int depth) const {
  line(out, depth, "Values rows=" + std::to_string(rows_.size()), estimate);
}

// ---- BGP ----

BgpScanOp::BgpScanOp(std::vector<TriplePlan> triples, GraphSpec graph)
    : triples_(std::move(triples)), graph_(std::move(graph)) {
  seedSafe = true;
  dedupe_ = graph_.kind == GraphSpec::Kind::Union ||
            (graph_.kind == GraphSpec::Kind::Set && graph_.set->size() > 1);
}

void BgpScanOp::open(ExecContext& ctx, const TermId* seed) {
  ctx_ = &ctx;
  levels_.resize(triples_.size());
  for (auto& l : levels_) {
    l.open = false;
    l.range = 0;
    // An in-memory cursor holds nothing and remembers where its last probe ended.
    if (!l.cursor.inMemory()) l.cursor = storage::QuadCursor();
    l.row.assign(width, 0);
  }
  std::copy(seed, seed + width, levels_[0].row.begin());
  result_.assign(width, 0);
  depth_ = 0;
  goal_ = 1;
  done_ = graph_.kind == GraphSpec::Kind::Nothing;
  if (!done_) done_ = !openLevel(0);
}

void BgpScanOp::close() {
  for (auto& l : levels_) {
    if (!l.cursor.inMemory()) l.cursor = storage::QuadCursor();
    l.open = false;
  }
}

// Prepares the cursor of level i for its current range; false if it cannot match.
bool BgpScanOp::openLevel(std::size_t i) {
  Level& l = levels_[i];
  const TriplePlan& t = triples_[i];
  const TermId* row = l.row.data();
  storage::QuadPattern pat;
  auto bind = [&](const ScanTerm& st, std::optional<TermId>& pos) {
    if (st.isVar) {
      if (row[st.slot]) pos = row[st.slot];
      return true;
    }
    if (st.id == 0) return false;
    pos = st.id;
    return true;
  };
  if (!bind(t.s, pat.s) || !bind(t.p, pat.p) || !bind(t.o, pat.o)) return false;
  switch (graph_.kind) {
    case GraphSpec::Kind::Store:
      pat.g = storage::kDefaultGraph;
      break;
    case GraphSpec::Kind::Fixed:
      pat.g = graph_.id;
      break;
    case GraphSpec::Kind::Var:
      if (row[graph_.slot]) {
        if (!graph_.inSet(row[graph_.slot]) || isLocalId(row[graph_.slot])) return false;
        pat.g = row[graph_.slot];
      } else {
        pat.namedGraphsOnly = true;
      }
      break;
    case GraphSpec::Kind::Set:
      if (graph_.set->empty()) return false;
      if (graph_.set->size() == 1) pat.g = graph_.set->front();
      break;
    case GraphSpec::Kind::Union:
      break;
    case GraphSpec::Kind::Nothing:
      return false;
  }
  l.open = true;
  l.hasPrev = false;
  l.replay = nullptr;
  l.recording = false;
  if (!t.ranges.empty() && !pat.o) {
    if (l.range >= t.ranges.size()) return false;
    pat.objectRange = std::pair(t.ranges[l.range].lo, t.ranges[l.range].hi);
  } else if (!l.hot) {
    // (Quads in memory are cheaper to read again than to replay.)
    l.key = {pat.s.value_or(0), pat.p.value_or(0), pat.o.value_or(0), pat.g ? *pat.g : ~TermId{0}};
    auto it = cache_.find(l.key);
    if (it != cache_.end()) {
      l.replay = &it->second;
      l.replayPos = 0;
      return true;
    }
    // Record only patterns asked for a second time: most probes are never repeated.
    l.recording = cachedQuads_ < kCacheLimit && !seen_.insert(KeyHash{}(l.key));
    l.recorded.clear();
  }
  ctx_->snapshot().rescan(l.cursor, pat);
  l.hot = l.cursor.inMemory();
  return true;
}

// Extends `in` with the quad's values; false when they clash with bindings.
[[gnu::always_inline]] inline bool BgpScanOp::match(const TriplePlan& t, const storage::Quad& q,
                                                    const TermId* in, TermId* outRow) const {
  std::copy(in, in + width, outRow);
  auto put = [&](const ScanTerm& st, TermId v) {
    if (!st.isVar) return true;
    TermId& cell = outRow[st.slot];
    if (cell && cell != v) return false;
    cell = v;
    return true;
  };
  if (!put(t.s, q.s) || !put(t.p, q.p) || !put(t.o, q.o)) return false;
  if (graph_.kind == GraphSpec::Kind::Var) {
    if (!graph_.inSet(q.g)) return false;
    TermId& cell = outRow[graph_.slot];
    if (cell && cell != q.g) return false;
    cell = q.g;
  }
  return true;
}

// advance() for a level read from memory without ranges or graph sets: no replay, no
// recording, few cases; inlined into next() (the general path is out of line).
[[gnu::always_inline]] inline bool BgpScanOp::advanceHot(Level& l, const TriplePlan& t,
                                                         TermId* outRow) {
  storage::Quad q;
  while (l.open) {
    if (!l.cursor.next(q)) {
      l.open = false;
      return false;
    }
    ctx_->check();
    if (dedupe_) {
      if (l.hasPrev && l.prev.s == q.s && l.prev.p == q.p && l.prev.o == q.o) continue;
      l.prev = q;
      l.hasPrev = true;
    }
    if (match(t, q, l.row.data(), outRow)) return true;
  }
  return false;
}

// Finds the next quad of level i consistent with its row; writes the extended row.
bool BgpScanOp::advance(std::size_t i, TermId* outRow) {
  Level& l = levels_[i];
  const TriplePlan& t = triples_[i];
  storage::Quad q;
  const bool dedupe = dedupe_;
  const bool ranged = !t.ranges.empty() && !(t.o.isVar ? l.row[t.o.slot] != 0 : true);
  for (;;) {
    if (!l.open) return false;
    if (l.replay) {
      if (l.replayPos >= l.replay->size()) {
        l.open = false;
        return false;
      }
      q = (*l.replay)[l.replayPos++];
      if (!match(t, q, l.row.data(), outRow)) continue;
      return true;
    }
    if (!l.cursor.next(q)) {
      l.open = false;
      if (l.recording) {
        cachedQuads_ += l.recorded.size() + 1;
        cache_.emplace(l.key, std::move(l.recorded));
        l.recorded = {};
        l.recording = false;
      }
      if (ranged && l.range + 1 < t.ranges.size()) {
        ++l.range;
        if (openLevel(i)) continue;
      }
      return false;
    }
    ctx_->check();
    if (ranged && t.ranges[l.range].nonInlineOnly && storage::isInlineId(q.o)) continue;
    if (dedupe) {
      if (graph_.kind == GraphSpec::Kind::Set && !graph_.inSet(q.g)) continue;
      if (l.hasPrev && l.prev.s == q.s && l.prev.p == q.p && l.prev.o == q.o) continue;
      l.prev = q;
      l.hasPrev = true;
    } else if (graph_.kind == GraphSpec::Kind::Set && !graph_.inSet(q.g)) {
      continue;
    }
    if (l.recording) {
      l.recorded.push_back(q);
      if (l.recorded.size() > kCacheLimit / 16) {
        l.recording = false;
        l.recorded = {};
      }
    }
    if (!match(t, q, l.row.data(), outRow)) continue;
    return true;
  }
}

bool BgpScanOp::next(Batch& out) {
  out.clear();
  const std::size_t n = triples_.size();
  auto advance = [this](std::size_t i, TermId* row) {
    Level& l = levels_[i];
    const TriplePlan& t = triples_[i];
    if (l.hot && t.ranges.empty() && graph_.kind != GraphSpec::Kind::Set)
      return advanceHot(l, t, row);
    return this->advance(i, row);
  };
  while (!done_ && out.rows() < goal_) {
    std::size_t i = depth_;
    if (i + 1 == n) {
      // The last level writes its rows straight into the batch.
      TermId* row = out.appendRow();
      while (advance(i, row)) {
        if (out.rows() >= goal_) {
          row = nullptr;
          break;
        }
        row = out.appendRow();
      }
      if (!row) break;
      out.popRow();
    } else if (advance(i, levels_[i + 1].row.data())) {
      levels_[i + 1].range = 0;
      if (openLevel(i + 1)) depth_ = i + 1;
      continue;
    }
    if (i == 0)
      done_ = true;
    else
      depth_ = i - 1;
  }
  goal_ = std::min(goal_ * 8, Batch::kTargetRows);
  return !out.empty();
}

void BgpScanOp::explain(std::string& out, int depth) const {
  line(out, depth, "BgpScan " + graph_.describe(), estimate);
  for (const auto& t : triples_) {
    indent(out, depth + 1);
    out += t.text;
    if (!t.ranges.empty()) out += "  range(" + std::to_string(t.ranges.size()) + ")";
    out += "\n";
  }
}

}  // namespace rkg::query::eval::detail
