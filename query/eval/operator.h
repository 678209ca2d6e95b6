// SPDX-License-Identifier: MIT
// Physical operators: a thin open / next batch / close base over rows of term ids.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "query/eval/context.h"

namespace rkg::query::eval {

/// Rows of `width` term ids each, stored flat; 0 is an unbound variable.
class Batch {
 public:
  /// Operators stop adding rows once a batch holds this many (one step may add a few more).
  static constexpr std::size_t kTargetRows = 512;

  explicit Batch(std::size_t width = 0) : width_(width) {}
  std::size_t width() const { return width_; }
  std::size_t rows() const { return width_ ? data_.size() / width_ : rows0_; }
  bool empty() const { return rows() == 0; }
  bool full() const { return rows() >= kTargetRows; }
  void clear() {
    data_.clear();
    rows0_ = 0;
  }
  TermId* row(std::size_t i) { return data_.data() + i * width_; }
  const TermId* row(std::size_t i) const { return data_.data() + i * width_; }
  /// Room for `n` rows without reallocating.
  void reserve(std::size_t n) { data_.reserve(n * width_); }
  /// Appends every row of `b` (same width).
  void append(const Batch& b) {
    if (width_ == 0) {
      rows0_ += b.rows();
      return;
    }
    data_.insert(data_.end(), b.data_.begin(), b.data_.end());
  }
  /// Appends a copy of `r` (width ids) and returns the new row.
  TermId* push(const TermId* r) {
    if (width_ == 0) {
      ++rows0_;
      return nullptr;
    }
    data_.insert(data_.end(), r, r + width_);
    return row(rows() - 1);
  }

 private:
  std::size_t width_;
  std::size_t rows0_ = 0;  // rows of a zero-width batch
  std::vector<TermId> data_;
};

/// A physical operator. `open(seed)` starts it with the bindings of `seed` fixed (a row of the
/// plan's width; all zero at the root), `next` fills a batch with at least one row and returns
/// true, or returns false once exhausted; `open` may be called again to restart. Only
/// operators whose `seedSafe()` holds may be used as the probed side of a bind join: for
/// them, opening with a seed is the same as joining with it.
class Operator {
 public:
  virtual ~Operator() = default;
  virtual void open(ExecContext& ctx, const TermId* seed) = 0;
  virtual bool next(Batch& out) = 0;
  virtual void close() {}
  /// One line per operator, children indented, for EXPLAIN.
  virtual void explain(std::string& out, int depth) const = 0;

  /// Estimated rows per open (for EXPLAIN and planning).
  double estimate = 1;
  /// Variables (slots) always / possibly bound by this operator's rows.
  std::vector<int> certain, maybe;
  bool seedSafe = false;
  std::size_t width = 0;
};

using OperatorPtr = std::unique_ptr<Operator>;

}  // namespace rkg::query::eval
