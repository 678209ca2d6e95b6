// SPDX-License-Identifier: MIT
// The hot-range cache: building, publishing and searching a predicate's in-memory arrays,
// and each read connection's view of them.
#include "storage/detail/hot_cache.h"

#include <algorithm>
#include <unordered_map>

#include "storage/detail/connection.h"

namespace rkg::storage::detail {

namespace {

using I64 = std::int64_t;

// The first row of [b, e) that is not `below`, searched forward from b in doubling steps:
// cheap when it is near, so probes in ascending key order walk an array about once.
template <class F>
const HotRow* gallop(const HotRow* b, const HotRow* e, F below) {
  const std::size_t n = static_cast<std::size_t>(e - b);
  if (n == 0 || !below(b[0])) return b;
  std::size_t lo = 0, step = 1;
  while (step < n && below(b[step])) {
    lo = step;
    step *= 2;
  }
  return std::partition_point(b + lo + 1, b + std::min(step, n), below);
}

}  // namespace

std::pair<const HotRow*, const HotRow*> hotBounds(const HotRun& run, const QuadPattern& q,
                                                  unsigned m, const HotRow* from) {
  const HotRow* b = run.rows.data();
  const HotRow* e = b + run.rows.size();
  auto onA = [&](I64 lo, I64 hi) {
    auto below = [&](const HotRow& r) { return static_cast<I64>(r.a) < lo; };
    b = from ? gallop(from, e, below) : std::partition_point(b, e, below);
    e = gallop(b, e, [&](const HotRow& r) { return static_cast<I64>(r.a) <= hi; });
  };
  auto onB = [&](I64 lo, I64 hi) {
    b = gallop(b, e, [&](const HotRow& r) { return static_cast<I64>(r.b) < lo; });
    e = gallop(b, e, [&](const HotRow& r) { return static_cast<I64>(r.b) <= hi; });
  };
  const TermId first = q.objectRange ? q.objectRange->first : 0;
  const TermId second = q.objectRange ? q.objectRange->second : 0;
  if (run.bySubject) {
    if (!q.s) return {b, e};  // one graph's quads: the whole array, filtered by the cursor
    onA(toSql(*q.s), toSql(*q.s));
    if (m & kO)
      onB(toSql(*q.o), toSql(*q.o));
    else if (m & kRange)
      onB(toSql(first), toSql(second));
  } else if (m & kO) {
    onA(toSql(*q.o), toSql(*q.o));
  } else if (m & kRange) {
    onA(toSql(first), toSql(second));
  }
  return {b, e};
}

void HotCache::resetTo(std::uint64_t version) {
  if (view_ && !view_->runs.empty()) ++stats_.resets;
  auto v = std::make_shared<HotView>();
  v->version = version;
  view_ = std::move(v);
  demand_.clear();
  epoch_.fetch_add(1, std::memory_order_acq_rel);
}

void HotCache::advanceTo(std::uint64_t version) {
  if (!view_ || version > lastNoted_) {
    // A version this process's writer did not announce: anything may have changed.
    allChanged_ = std::max(allChanged_, version);
    resetTo(version);
    return;
  }
  const std::uint64_t old = view_->version;
  auto v = std::make_shared<HotView>();
  v->version = version;
  for (const auto& [key, e] : view_->runs) {
    if (changedAt(e.run->p) <= old) {
      v->runs.emplace(key, e);
      v->bytes += e.run->bytes();
      ++stats_.carried;
    } else {
      ++stats_.dropped;
    }
  }
  // The scan costs of unchanged predicates go on counting; builds in flight are void.
  for (auto it = demand_.begin(); it != demand_.end();) {
    if (changedAt(static_cast<TermId>(it->first >> 1)) > old) {
      it = demand_.erase(it);
    } else {
      it->second.claimed = false;
      ++it;
    }
  }
  view_ = std::move(v);
  epoch_.fetch_add(1, std::memory_order_acq_rel);
}

void HotCache::noteCommit(std::uint64_t version, const std::vector<TermId>& predicates, bool all) {
  std::lock_guard lock(mu_);
  // Versions between the last announced one and this one were another process's commits.
  if (version > lastNoted_ + 1) allChanged_ = std::max(allChanged_, version - 1);
  if (all) allChanged_ = std::max(allChanged_, version);
  for (TermId p : predicates) {
    std::uint64_t& c = lastChange_[p];
    c = std::max(c, version);
  }
  lastNoted_ = std::max(lastNoted_, version);
}

void HotCache::noteFailure() {
  std::lock_guard lock(mu_);
  allChanged_ = std::max(allChanged_, lastNoted_);
}

std::shared_ptr<const HotView> HotCache::view(std::uint64_t version) {
  std::lock_guard lock(mu_);
  if (!view_ || view_->version < version) advanceTo(version);
  // An older snapshot gets the newer view too: HotView::find gives it only the arrays of
  // predicates unchanged since its version.
  return view_;
}

HotCache::Want HotCache::demand(std::uint64_t version, std::uint64_t key, std::uint64_t units,
                                bool claim) {
  std::lock_guard lock(mu_);
  if (!view_ || view_->version < version) advanceTo(version);
  if (view_->version != version || view_->runs.count(key)) return Want::No;
  Demand& d = demand_[key];
  d.units += units;
  if (d.claimed || d.refused) return Want::No;
  if (claim && view_->runs.count(key ^ 1)) {
    // The other order of the predicate is in memory: this one is a copy and a sort away.
    d.claimed = true;
    return Want::Build;
  }
  if (d.units < min_) return Want::No;
  if (d.size == UINT64_MAX) return Want::Size;
  // Half the build's cost spent on scans: queries repeat, so build (at worst ~1.5x the work).
  if (2 * d.units < d.size || !claim) return Want::No;
  d.claimed = true;
  return Want::Build;
}

bool HotCache::derivable(std::uint64_t version, std::uint64_t key) const {
  std::lock_guard lock(mu_);
  if (!view_ || view_->version != version || !view_->runs.count(key ^ 1)) return false;
  auto it = demand_.find(key);
  return it == demand_.end() || !it->second.refused;
}

void HotCache::setSize(std::uint64_t version, std::uint64_t key, std::uint64_t size) {
  std::lock_guard lock(mu_);
  if (view_ && view_->version == version) demand_[key].size = size;
}

std::size_t HotCache::budget(std::uint64_t version) const {
  std::lock_guard lock(mu_);
  if (!view_ || view_->version != version) return 0;
  return view_->bytes < cap_ ? cap_ - view_->bytes : 0;
}

std::shared_ptr<const HotView> HotCache::publish(std::uint64_t version, std::uint64_t key,
                                                 std::shared_ptr<const HotRun> run) {
  std::lock_guard lock(mu_);
  if (!view_ || view_->version != version) return nullptr;
  Demand& d = demand_[key];
  d.claimed = false;
  // A commit announced meanwhile changed the predicate: the array is of the past already.
  const std::uint64_t from = run ? changedAt(run->p) : 0;
  if (run && from > version) return nullptr;
  if (!run || view_->bytes + run->bytes() > cap_) {
    d.refused = true;
    ++stats_.refused;
    return nullptr;
  }
  auto v = std::make_shared<HotView>(*view_);
  v->bytes += run->bytes();
  v->runs[key] = HotEntry{std::move(run), from};
  view_ = v;
  ++stats_.builds;
  epoch_.fetch_add(1, std::memory_order_acq_rel);
  return v;
}

HotCacheStats HotCache::stats() const {
  std::lock_guard lock(mu_);
  HotCacheStats s = stats_;
  if (view_) {
    s.version = view_->version;
    s.runs = view_->runs.size();
    s.bytes = view_->bytes;
  }
  return s;
}

// ---------------------------------------------------------------- a read connection's view

void Connection::beginRead() {
  version.reset();
  if (touch.step()) version = static_cast<std::uint64_t>(touch.int64(0));
  touch.reset();
  demand_.clear();
  hot_.reset();
  if (hotCache && version) {
    hotEpoch_ = hotCache->epoch();
    hot_ = hotCache->view(*version);
  }
}

const HotRun* Connection::usable(std::uint64_t key) const {
  return hot_ ? hot_->find(key, *version) : nullptr;
}

void Connection::endRead() {
  if (hotCache && version) {
    for (auto& [key, d] : demand_) {
      if (d.pending == 0) continue;
      // Reported only: the next transaction that scans the array builds it.
      if (hotCache->demand(*version, key, d.pending, false) == HotCache::Want::Size)
        hotCache->setSize(*version, key, predicateSize(key));
      d.pending = 0;
    }
  }
  demand_.clear();
  hot_.reset();
  heldViews_.clear();
  version.reset();
}

std::uint64_t Connection::predicateSize(std::uint64_t key) {
  // From the statistics of the last analyze() (0 when the predicate is not in them: the
  // minimum demand alone decides).
  pstatsQuads.bind(1, toSql(key >> 1));
  std::uint64_t n = pstatsQuads.step() ? static_cast<std::uint64_t>(pstatsQuads.int64(0)) : 0;
  pstatsQuads.reset();
  return n;
}

void Connection::refreshHot() {
  hotEpoch_ = hotCache->epoch();
  // Cursors may point into the arrays of the view held so far: it stays until the
  // transaction ends. (A newer view lacks the arrays of predicates changed since; one of the
  // same version only grows.)
  if (auto v = hotCache->view(*version); v && v != hot_) {
    if (hot_) heldViews_.push_back(std::move(hot_));
    hot_ = std::move(v);
  }
}

bool Connection::hasHot(TermId p, bool bySubject, std::optional<TermId> onlyGraph) {
  if (!hotCache || !version) return false;
  if (hotCache->epoch() != hotEpoch_) refreshHot();
  const std::uint64_t key = HotCache::key(p, bySubject);
  if (!hot_) return false;
  // The other order holds the same quads, so it answers for the graph's share too.
  auto serves = [&](const HotRun& run) { return !onlyGraph || run.servesGraph(*onlyGraph); };
  if (const HotRun* run = usable(key)) return serves(*run);
  const HotRun* twin = usable(key ^ 1);
  return twin && serves(*twin) && hotCache->derivable(*version, key);
}

const HotRun* Connection::hotRun(TermId p, bool bySubject) {
  if (!hotCache || !version) return nullptr;
  if (hotCache->epoch() != hotEpoch_) refreshHot();
  const std::uint64_t key = HotCache::key(p, bySubject);
  if (const HotRun* run = usable(key)) return run;
  LocalDemand& d = demand_[key];
  // With the other order in memory the cache builds this one on the first ask.
  const bool derive = !d.noDerive && usable(key ^ 1);
  if (!derive && d.checked && d.pending < kFlushUnits) return nullptr;
  d.checked = true;
  HotCache::Want w = hotCache->demand(*version, key, d.pending, true);
  d.pending = 0;
  if (derive && w == HotCache::Want::No) d.noDerive = true;
  if (w == HotCache::Want::Size) {
    hotCache->setSize(*version, key, predicateSize(key));
    w = hotCache->demand(*version, key, 0, true);
  }
  if (w != HotCache::Want::Build) return nullptr;
  std::shared_ptr<const HotRun> run;
  try {
    run = buildHot(p, bySubject, hotCache->budget(*version));
  } catch (...) {
    hotCache->publish(*version, key, nullptr);
    throw;
  }
  std::shared_ptr<const HotView> v = hotCache->publish(*version, key, run);
  if (!v) return nullptr;  // refused, or the cache moved on to newer data
  if (hot_) heldViews_.push_back(std::move(hot_));
  hot_ = std::move(v);
  return run.get();
}

std::shared_ptr<const HotRun> Connection::buildHot(TermId p, bool bySubject, std::size_t budget) {
  auto run = std::make_shared<HotRun>();
  run->p = p;
  run->bySubject = bySubject;
  auto& rows = run->rows;
  const HotRun* other = usable(HotCache::key(p, !bySubject));
  if (other) {
    if (other->rows.size() * sizeof(HotRow) > budget) return nullptr;
    rows.reserve(other->rows.size());
    for (const HotRow& r : other->rows) rows.push_back({r.b, r.a, r.g});
    run->graphRows = other->graphRows;
  } else {
    // One pass over the predicate's POSG range: rows come as (o, s, g) in index order.
    Stmt st(db.get(), "SELECT o, s, g FROM quads INDEXED BY q_posg WHERE p=?1");
    st.bind(1, toSql(p));
    while (st.step()) {
      if ((rows.size() + 1) * sizeof(HotRow) > budget) return nullptr;
      rows.push_back({fromSql(st.int64(0)), fromSql(st.int64(1)), fromSql(st.int64(2))});
    }
    if (bySubject)
      for (HotRow& r : rows) std::swap(r.a, r.b);
    std::unordered_map<TermId, std::uint64_t> perGraph;
    for (const HotRow& r : rows) ++perGraph[r.g];
    run->graphRows.assign(perGraph.begin(), perGraph.end());
    std::sort(run->graphRows.begin(), run->graphRows.end());
  }
  if (bySubject || other)
    std::sort(rows.begin(), rows.end(), [](const HotRow& x, const HotRow& y) {
      if (x.a != y.a) return static_cast<I64>(x.a) < static_cast<I64>(y.a);
      if (x.b != y.b) return static_cast<I64>(x.b) < static_cast<I64>(y.b);
      return static_cast<I64>(x.g) < static_cast<I64>(y.g);
    });
  rows.shrink_to_fit();
  return run;
}

}  // namespace rkg::storage::detail
