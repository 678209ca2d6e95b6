// SPDX-License-Identifier: MIT
// Physical operators: a thin open / next batch / close base over rows of term ids.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "query/eval/context.h"

namespace rkg::query::eval {

/// Rows of `width` term ids each, stored flat; 0 is an unbound variable. The buffer only
/// grows (clearing keeps it), so refilling a batch allocates nothing.
class Batch {
 public:
  /// Operators stop adding rows once a batch holds this many (one step may add a few more).
  static constexpr std::size_t kTargetRows = 512;

  explicit Batch(std::size_t width = 0) : width_(width) {}
  std::size_t width() const { return width_; }
  std::size_t rows() const { return rows_; }
  bool empty() const { return rows_ == 0; }
  bool full() const { return rows_ >= kTargetRows; }
  void clear() { rows_ = 0; }
  TermId* row(std::size_t i) { return data_.data() + i * width_; }
  const TermId* row(std::size_t i) const { return data_.data() + i * width_; }
  /// Room for `n` rows without reallocating.
  void reserve(std::size_t n) {
    if (n * width_ > data_.size()) data_.resize(n * width_);
  }
  /// Appends every row of `b` (same width).
  void append(const Batch& b) {
    room(rows_ + b.rows_);
    std::copy(b.data_.data(), b.data_.data() + b.rows_ * width_, data_.data() + rows_ * width_);
    rows_ += b.rows_;
  }
  /// Appends a row to be filled in (its ids are unspecified) and returns it.
  TermId* appendRow() {
    room(rows_ + 1);
    return data_.data() + (rows_++) * width_;
  }
  /// Removes the last row.
  void popRow() { --rows_; }
  /// Swaps the rows of two batches of the same width.
  void swapRows(Batch& b) {
    data_.swap(b.data_);
    std::swap(rows_, b.rows_);
  }
  /// Appends a copy of `r` (width ids) and returns the new row.
  TermId* push(const TermId* r) {
    TermId* d = appendRow();
    for (std::size_t i = 0; i < width_; ++i) d[i] = r[i];
    return width_ ? d : nullptr;
  }

 private:
  void room(std::size_t rows) {
    if (rows * width_ > data_.size()) data_.resize(std::max(rows * width_, data_.size() * 2));
  }
  std::size_t width_;
  std::size_t rows_ = 0;
  std::vector<TermId> data_;  // capacity in ids; the first rows_ * width_ are rows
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
