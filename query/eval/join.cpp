// SPDX-License-Identifier: MIT
// Binary operators: bind (index nested-loop) join, hash join, left join, minus, union.
#include <algorithm>

#include "query/eval/detail/operators.h"

namespace rkg::query::eval::detail {
namespace {

std::string slots(const std::vector<int>& keys) {
  std::string s = "(";
  for (std::size_t i = 0; i < keys.size(); ++i) s += (i ? " #" : "#") + std::to_string(keys[i]);
  return s + ")";
}

// Merges `b` into `a` (width ids); false when they disagree on a bound variable.
bool compatibleMerge(const TermId* a, const TermId* b, TermId* out, std::size_t width) {
  for (std::size_t i = 0; i < width; ++i) {
    if (a[i] && b[i] && a[i] != b[i]) return false;
    out[i] = a[i] ? a[i] : b[i];
  }
  return true;
}

}  // namespace

// ---- RowTable ----

void RowTable::addColumns(const std::vector<int>& more) {
  std::vector<int> cols = cols_;
  cols.insert(cols.end(), more.begin(), more.end());
  std::sort(cols.begin(), cols.end());
  cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
  if (cols.size() == cols_.size()) return;
  // Re-lay the rows stored so far (rare: the first batch usually shows every column).
  std::vector<TermId> data(count_ * cols.size(), 0);
  for (std::size_t i = 0; i < count_; ++i)
    for (std::size_t c = 0, d = 0; c < cols_.size(); ++c) {
      while (cols[d] != cols_[c]) ++d;
      data[i * cols.size() + d] = data_[i * cols_.size() + c];
    }
  data_ = std::move(data);
  cols_ = std::move(cols);
}

void RowTable::build(Operator& op, ExecContext& ctx, const TermId* seed, std::vector<int> keys) {
  keys_ = std::move(keys);
  cols_.clear();
  data_.clear();
  count_ = 0;
  const std::size_t width = op.width;
  Batch b(width);
  std::vector<int> more;
  op.open(ctx, seed);
  while (op.next(b)) {
    more.clear();
    if (cols_.size() < width) {
      // Slots bound in this batch but not yet stored (cols_ is sorted).
      for (std::size_t k = 0, c = 0; k < width; ++k) {
        if (c < cols_.size() && cols_[c] == static_cast<int>(k)) {
          ++c;
          continue;
        }
        for (std::size_t i = 0; i < b.rows(); ++i)
          if (b.row(i)[k]) {
            more.push_back(static_cast<int>(k));
            break;
          }
      }
    }
    if (!more.empty()) {
      addColumns(more);
      if (data_.capacity() < count_ * cols_.size() + 1)
        data_.reserve(static_cast<std::size_t>(std::clamp(op.estimate, 16.0, 1048576.0)) *
                      cols_.size());
    }
    const std::size_t n = cols_.size(), rows = b.rows();
    const int* cols = cols_.data();
    for (std::size_t i = 0; i < rows; ++i) {
      const TermId* r = b.row(i);
      for (std::size_t c = 0; c < n; ++c) data_.push_back(r[cols[c]]);
    }
    count_ += rows;
    ctx.check();
  }
  op.close();
  // Keys must be bound in every stored row; otherwise every probe scans all rows.
  keyPos_.clear();
  for (int k : keys_) {
    auto it = std::lower_bound(cols_.begin(), cols_.end(), k);
    if (it == cols_.end() || *it != k) {
      keys_.clear();
      break;
    }
    keyPos_.push_back(static_cast<std::size_t>(it - cols_.begin()));
  }
  const std::size_t n = cols_.size();
  for (std::size_t i = 0; i < count_ && !keys_.empty(); ++i)
    for (std::size_t p : keyPos_)
      if (data_[i * n + p] == 0) {
        keys_.clear();
        break;
      }
  heads_.clear();
  next_.clear();
  if (keys_.empty()) {
    keyPos_.clear();
    return;
  }
  std::size_t buckets = 16;
  while (buckets < count_ * 2) buckets *= 2;
  mask_ = buckets - 1;
  heads_.assign(buckets, 0);
  next_.assign(count_, 0);
  for (std::size_t i = 0; i < count_; ++i) {
    std::uint64_t h = kSeed;
    for (std::size_t p : keyPos_) h = mix(h, data_[i * n + p]);
    std::uint32_t& head = heads_[h & mask_];
    next_[i] = head;
    head = static_cast<std::uint32_t>(i + 1);
  }
}

// ---- BindJoin ----

BindJoinOp::BindJoinOp(OperatorPtr left, OperatorPtr right)
    : left_(std::move(left)), right_(std::move(right)) {
  seedSafe = left_->seedSafe && right_->seedSafe;
}

void BindJoinOp::open(ExecContext& ctx, const TermId* seed) {
  ctx_ = &ctx;
  leftRows_ = Batch(width);
  rightRows_ = Batch(width);
  left_->open(ctx, seed);
  leftPos_ = 0;
  goal_ = 1;
  rightOpen_ = false;
  leftDone_ = false;
}

bool BindJoinOp::next(Batch& out) {
  out.clear();
  while (out.rows() < goal_) {
    if (rightOpen_) {
      if (right_->next(rightRows_)) {
        if (out.empty())
          out.swapRows(rightRows_);
        else
          out.append(rightRows_);
        continue;
      }
      right_->close();
      rightOpen_ = false;
    }
    if (leftPos_ >= leftRows_.rows()) {
      if (leftDone_ || !left_->next(leftRows_)) {
        leftDone_ = true;
        break;
      }
      leftPos_ = 0;
    }
    right_->open(*ctx_, leftRows_.row(leftPos_++));
    rightOpen_ = true;
  }
  goal_ = std::min(goal_ * 8, Batch::kTargetRows);
  return !out.empty();
}

void BindJoinOp::close() {
  if (rightOpen_) right_->close();
  rightOpen_ = false;
  left_->close();
}

void BindJoinOp::explain(std::string& out, int depth) const {
  line(out, depth, "BindJoin", estimate);
  left_->explain(out, depth + 1);
  right_->explain(out, depth + 1);
}

// ---- HashJoin ----

HashJoinOp::HashJoinOp(OperatorPtr left, OperatorPtr right, std::vector<int> keys,
                       std::vector<int> buildVars, bool reuse)
    : left_(std::move(left)),
      right_(std::move(right)),
      keys_(std::move(keys)),
      buildVars_(std::move(buildVars)),
      reuse_(reuse) {
  seedSafe = left_->seedSafe && reuse_;
}

void HashJoinOp::open(ExecContext& ctx, const TermId* seed) {
  ctx_ = &ctx;
  std::vector<TermId> key;
  for (int v : buildVars_) key.push_back(seed[v]);
  if (!reuse_ || !built_ || key != builtFor_) {
    // The build side sees only its own variables of the seed.
    std::vector<TermId> buildSeed(width, 0);
    for (int v : buildVars_) buildSeed[static_cast<std::size_t>(v)] = seed[v];
    table_.build(*right_, ctx, reuse_ ? buildSeed.data() : seed, keys_);
    built_ = true;
    builtFor_ = std::move(key);
  }
  left_->open(ctx, seed);
  in_ = Batch(width);
}

bool HashJoinOp::next(Batch& out) {
  out.clear();
  std::vector<TermId> merged(width);
  while (out.empty()) {
    if (table_.size() == 0 || !left_->next(in_)) return false;
    for (std::size_t i = 0; i < in_.rows(); ++i) {
      const TermId* l = in_.row(i);
      table_.probe(l, [&](const TermId* r) {
        if (table_.merge(l, r, merged.data(), width)) out.push(merged.data());
      });
    }
  }
  return true;
}

void HashJoinOp::close() { left_->close(); }

void HashJoinOp::explain(std::string& out, int depth) const {
  line(out, depth, "HashJoin keys=" + slots(keys_) + (reuse_ ? " (build once)" : ""), estimate);
  left_->explain(out, depth + 1);
  right_->explain(out, depth + 1);
}

// ---- MergeJoin ----

MergeJoinOp::MergeJoinOp(OperatorPtr left, OperatorPtr right, int slot, std::vector<int> vars)
    : left_(std::move(left)), right_(std::move(right)), slot_(slot), vars_(std::move(vars)) {
  seedSafe = true;
}

void MergeJoinOp::open(ExecContext& ctx, const TermId* seed) {
  ctx_ = &ctx;
  lb_ = Batch(width);
  rb_ = Batch(width);
  group_ = Batch(width);
  merged_.assign(width, 0);
  lpos_ = rpos_ = 0;
  haveGroup_ = rightOpen_ = false;
  probed_ = false;
  for (int v : vars_) probed_ |= seed[v] != 0;
  left_->open(ctx, seed);
  ldone_ = false;
  rdone_ = true;
  if (!probed_) {
    right_->open(ctx, seed);
    rdone_ = false;
  }
}

bool MergeJoinOp::peek(Operator& op, Batch& b, std::size_t& pos, bool& done) {
  while (pos >= b.rows()) {
    if (done || !op.next(b)) {
      done = true;
      return false;
    }
    pos = 0;
  }
  return true;
}

bool MergeJoinOp::nextProbed(Batch& out) {
  while (out.rows() < Batch::kTargetRows) {
    if (rightOpen_) {
      if (right_->next(rb_)) {
        const TermId* l = lb_.row(lpos_ - 1);
        for (std::size_t i = 0; i < rb_.rows(); ++i)
          if (compatibleMerge(l, rb_.row(i), merged_.data(), width)) out.push(merged_.data());
        continue;
      }
      right_->close();
      rightOpen_ = false;
    }
    if (!peek(*left_, lb_, lpos_, ldone_)) break;
    right_->open(*ctx_, lb_.row(lpos_++));
    rightOpen_ = true;
  }
  return !out.empty();
}

bool MergeJoinOp::next(Batch& out) {
  out.clear();
  if (probed_) return nextProbed(out);
  auto key = [&](const TermId* r) { return static_cast<std::int64_t>(r[slot_]); };
  while (out.rows() < Batch::kTargetRows && peek(*left_, lb_, lpos_, ldone_)) {
    const TermId* l = lb_.row(lpos_);
    const std::int64_t k = key(l);
    if (!haveGroup_ || k != groupKey_) {
      // Gather the right rows with key k (those below it match no left row).
      group_.clear();
      while (peek(*right_, rb_, rpos_, rdone_) && key(rb_.row(rpos_)) < k) ++rpos_;
      while (peek(*right_, rb_, rpos_, rdone_) && key(rb_.row(rpos_)) == k)
        group_.push(rb_.row(rpos_++));
      groupKey_ = k;
      haveGroup_ = true;
      if (group_.empty() && rdone_) {
        ldone_ = true;  // the right side is exhausted: no later left row can match
        lpos_ = lb_.rows();
        break;
      }
    }
    for (std::size_t i = 0; i < group_.rows(); ++i)
      if (compatibleMerge(l, group_.row(i), merged_.data(), width)) out.push(merged_.data());
    ++lpos_;
    ctx_->check();
  }
  return !out.empty();
}

void MergeJoinOp::close() {
  if (rightOpen_ || !probed_) right_->close();
  rightOpen_ = false;
  left_->close();
}

void MergeJoinOp::explain(std::string& out, int depth) const {
  line(out, depth, "MergeJoin on #" + std::to_string(slot_), estimate);
  left_->explain(out, depth + 1);
  right_->explain(out, depth + 1);
}

// ---- LeftJoin ----

LeftJoinOp::LeftJoinOp(OperatorPtr left, OperatorPtr right, std::vector<CompiledExpr> filter,
                       std::vector<int> keys, bool bindRight, std::string filterText)
    : left_(std::move(left)),
      right_(std::move(right)),
      filter_(std::move(filter)),
      keys_(std::move(keys)),
      bindRight_(bindRight),
      filterText_(std::move(filterText)) {}

void LeftJoinOp::open(ExecContext& ctx, const TermId* seed) {
  ctx_ = &ctx;
  if (!bindRight_) table_.build(*right_, ctx, seed, keys_);
  left_->open(ctx, seed);
  in_ = Batch(width);
  rb_ = Batch(width);
  merged_.assign(width, 0);
}

bool LeftJoinOp::pass(const TermId* merged) {
  for (const auto& f : filter_)
    if (evalBool(f, merged, *ctx_) != expr::Tri::True) return false;
  return true;
}

bool LeftJoinOp::next(Batch& out) {
  out.clear();
  while (out.empty()) {
    if (!left_->next(in_)) return false;
    for (std::size_t i = 0; i < in_.rows(); ++i) {
      const TermId* l = in_.row(i);
      bool matched = false;
      if (bindRight_) {
        right_->open(*ctx_, l);
        while (right_->next(rb_)) {
          for (std::size_t j = 0; j < rb_.rows(); ++j) {
            if (!compatibleMerge(l, rb_.row(j), merged_.data(), width)) continue;
            if (!pass(merged_.data())) continue;
            out.push(merged_.data());
            matched = true;
          }
        }
        right_->close();
      } else {
        table_.probe(l, [&](const TermId* r) {
          if (!table_.merge(l, r, merged_.data(), width)) return;
          if (!pass(merged_.data())) return;
          out.push(merged_.data());
          matched = true;
        });
      }
      if (!matched) out.push(l);
    }
  }
  return true;
}

void LeftJoinOp::close() { left_->close(); }

void LeftJoinOp::explain(std::string& out, int depth) const {
  std::string t = bindRight_ ? "IndexLeftJoin" : "HashLeftJoin keys=" + slots(keys_);
  if (!filterText_.empty()) t += " filter " + filterText_;
  line(out, depth, t, estimate);
  left_->explain(out, depth + 1);
  right_->explain(out, depth + 1);
}

// ---- Minus ----

MinusOp::MinusOp(OperatorPtr left, OperatorPtr right, std::vector<int> keys, bool probe)
    : left_(std::move(left)), right_(std::move(right)), keys_(std::move(keys)), probe_(probe) {}

void MinusOp::open(ExecContext& ctx, const TermId* seed) {
  ctx_ = &ctx;
  if (!probe_) {
    std::vector<TermId> none(width, 0);
    table_.build(*right_, ctx, none.data(), keys_);
  }
  left_->open(ctx, seed);
  in_ = Batch(width);
  probed_ = Batch(width);
}

bool MinusOp::matches(const TermId* l) {
  if (probe_) {
    // Seeded with the whole row: the right side's rows are its solutions compatible with
    // `l`, and they share the key variables, so any one removes it.
    right_->open(*ctx_, l);
    const bool any = right_->next(probed_);
    right_->close();
    return any;
  }
  bool removed = false;
  table_.probe(l, [&](const TermId* r) {
    if (!removed && table_.sharesAndAgrees(l, r)) removed = true;
  });
  return removed;
}

bool MinusOp::next(Batch& out) {
  out.clear();
  while (out.empty()) {
    if (!left_->next(in_)) return false;
    for (std::size_t i = 0; i < in_.rows(); ++i)
      if (!matches(in_.row(i))) out.push(in_.row(i));
  }
  return true;
}

void MinusOp::close() { left_->close(); }

void MinusOp::explain(std::string& out, int depth) const {
  line(out, depth, std::string(probe_ ? "Minus probe" : "Minus") + " keys=" + slots(keys_),
       estimate);
  left_->explain(out, depth + 1);
  right_->explain(out, depth + 1);
}

// ---- Union ----

UnionOp::UnionOp(OperatorPtr left, OperatorPtr right)
    : left_(std::move(left)), right_(std::move(right)) {
  seedSafe = left_->seedSafe && right_->seedSafe;
}

void UnionOp::open(ExecContext& ctx, const TermId* seed) {
  ctx_ = &ctx;
  seed_.assign(seed, seed + width);
  side_ = 0;
  left_->open(ctx, seed);
}

bool UnionOp::next(Batch& out) {
  if (side_ == 0) {
    if (left_->next(out)) return true;
    left_->close();
    side_ = 1;
    right_->open(*ctx_, seed_.data());
  }
  if (side_ == 1) {
    if (right_->next(out)) return true;
    right_->close();
    side_ = 2;
  }
  out.clear();
  return false;
}

void UnionOp::close() {
  if (side_ == 0) left_->close();
  if (side_ == 1) right_->close();
  side_ = 2;
}

void UnionOp::explain(std::string& out, int depth) const {
  line(out, depth, "Union", estimate);
  left_->explain(out, depth + 1);
  right_->explain(out, depth + 1);
}

}  // namespace rkg::query::eval::detail
