// SPDX-License-Identifier: MIT
// The execution context: decoding with a cache, query-local terms, deadline checks.
#include "query/eval/context.h"

#include "query/expr/order.h"

namespace rkg::query::eval {

ExecContext::ExecContext(const storage::Snapshot& snapshot, Dataset dataset, std::string baseIri,
                         std::optional<Clock::time_point> deadline, const std::atomic<bool>* cancel)
    : snap_(snapshot),
      dataset_(std::move(dataset)),
      functions_(std::move(baseIri)),
      deadline_(deadline),
      cancel_(cancel) {
  decoded_.reserve(1024);
}

void ExecContext::checkNow() {
  if (cancel_ && cancel_->load(std::memory_order_relaxed)) throw QueryCancelled();
  if (deadline_ && Clock::now() > *deadline_) throw DeadlineExceeded();
}

std::string ExecContext::key(const Term& t) {
  std::string k;
  k.reserve(t.value.size() + t.datatype.size() + t.lang.size() + 3);
  k += static_cast<char>('0' + static_cast<int>(t.kind));
  k += t.value;
  k += '\0';
  k += t.datatype;
  k += '\0';
  k += t.lang;
  return k;
}

const Term& ExecContext::term(TermId id) {
  if (isLocalId(id)) return locals_[id >> 3];
  auto it = decoded_.find(id);
  if (it != decoded_.end()) return it->second;
  Term t = storage::isInlineId(id) ? storage::inlineTerm(id) : snap_.decode(id);
  return decoded_.emplace(id, std::move(t)).first->second;
}

std::optional<TermId> ExecContext::find(const Term& t) {
  if (auto id = storage::inlineId(t.view())) return id;
  std::string k = key(t);
  auto it = ids_.find(k);
  if (it != ids_.end()) return it->second;
  auto id = snap_.lookup(t.view());
  if (id) ids_.emplace(std::move(k), *id);
  return id;
}

TermId ExecContext::intern(const Term& t) {
  if (auto id = storage::inlineId(t.view())) return *id;
  std::string k = key(t);
  auto it = ids_.find(k);
  if (it != ids_.end()) return it->second;
  TermId id;
  if (auto stored = snap_.lookup(t.view())) {
    id = *stored;
  } else {
    id = (static_cast<TermId>(locals_.size()) << 3) | kLocalTag;
    locals_.push_back(t);
  }
  ids_.emplace(std::move(k), id);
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
