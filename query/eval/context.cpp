// SPDX-License-Identifier: MIT
// The execution context: decoding with a cache, query-local terms, deadline checks.
#include "query/eval/context.h"

#include <algorithm>

#include "query/expr/order.h"

namespace rkg::query::eval {

std::vector<TermId> graphIds(const storage::Snapshot& snap, const std::vector<std::string>& iris) {
  std::vector<TermId> out;
  for (const auto& iri : iris)
    if (auto id = snap.lookup(storage::Term::iri(iri))) out.push_back(*id);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

ExecContext::ExecContext(const storage::Snapshot& snapshot, Dataset dataset, std::string baseIri,
                         std::optional<Clock::time_point> deadline, const std::atomic<bool>* cancel)
    : snap_(snapshot),
      dataset_(std::move(dataset)),
      functions_(std::move(baseIri)),
      deadline_(deadline),
      cancel_(cancel) {
  index_.assign(64, {0, 0});  // grows with the decoded terms; small queries decode a few
}

void ExecContext::checkNow() {
  if (cancel_ && cancel_->load(std::memory_order_relaxed)) throw QueryCancelled();
  if (deadline_ && Clock::now() > *deadline_) throw DeadlineExceeded();
}

std::string_view ExecContext::key(const storage::TermView& t) {
  keyBuf_.clear();
  keyBuf_ += static_cast<char>('0' + static_cast<int>(t.kind));
  keyBuf_ += t.value;
  keyBuf_ += '\0';
  keyBuf_ += t.datatype;
  keyBuf_ += '\0';
  keyBuf_ += t.lang;
  return keyBuf_;
}

const Term& ExecContext::decodeSlow(TermId id) {
  terms_.push_back(storage::isInlineId(id) ? storage::inlineTerm(id) : snap_.decode(id));
  if ((terms_.size() + 1) * 2 > index_.size()) {
    // Grow to keep the load factor under one half; every stored id is re-inserted.
    std::vector<std::pair<TermId, std::uint32_t>> old(index_.size() * 2, {0, 0});
    old.swap(index_);
    const std::size_t mask = index_.size() - 1;
    for (const auto& e : old) {
      if (e.first == 0) continue;
      std::size_t i = hashId(e.first) & mask;
      while (index_[i].first != 0) i = (i + 1) & mask;
      index_[i] = e;
    }
  }
  const std::size_t mask = index_.size() - 1;
  std::size_t i = hashId(id) & mask;
  while (index_[i].first != 0) i = (i + 1) & mask;
  index_[i] = {id, static_cast<std::uint32_t>(terms_.size() - 1)};
  return terms_.back();
}

std::optional<TermId> ExecContext::find(const storage::TermView& t) {
  if (auto id = storage::inlineId(t)) return id;
  std::string_view k = key(t);
  auto it = ids_.find(k);
  if (it != ids_.end()) return it->second;
  auto id = snap_.lookup(t);
  if (id) ids_.emplace(std::string(key(t)), *id);  // (lookup may not touch keyBuf_; rebuilt)
  return id;
}

TermId ExecContext::intern(const Term& t) {
  if (auto id = storage::inlineId(t.view())) return *id;
  auto it = ids_.find(key(t.view()));
  if (it != ids_.end()) return it->second;
  TermId id;
  if (auto stored = snap_.lookup(t.view())) {
    id = *stored;
  } else {
    id = (static_cast<TermId>(locals_.size()) << 3) | kLocalTag;
    locals_.push_back(t);
  }
  ids_.emplace(std::string(key(t.view())), id);
  return id;
}

int compareIds(ExecContext& ctx, TermId a, TermId b) {
  if (a == b) return 0;
  if (a == 0) return -1;
  if (b == 0) return 1;
  auto ta = storage::idTag(a), tb = storage::idTag(b);
  if (ta == tb && ta == storage::IdTag::Integer)
    return static_cast<std::int64_t>(a) < static_cast<std::int64_t>(b) ? -1 : 1;
  if (ta == tb && ta == storage::IdTag::DateTime) {
    auto ma = storage::inlineDateTimeMillis(a), mb = storage::inlineDateTimeMillis(b);
    if (ma != mb) return ma < mb ? -1 : 1;
  }
  storage::TermView va = ctx.term(a).view();
  storage::TermView vb = ctx.term(b).view();
  return expr::orderCompare(&va, &vb);
}

}  // namespace rkg::query::eval
