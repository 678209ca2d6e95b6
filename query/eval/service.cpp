// SPDX-License-Identifier: MIT
// SERVICE: remote solutions as rows, alone or joined with batches of outer rows.
#include "query/eval/service.h"

#include <unordered_map>
#include <unordered_set>

#include "query/error.h"
#include "query/eval/context.h"

namespace rkg::query::eval {
namespace {

/// The remote solutions of one request as rows of service-variable ids (0: unbound), in the
/// order of ServiceSpec::vars.
class Collect final : public ServiceSink {
 public:
  Collect(ExecContext& ctx, const ServiceSpec& spec) : ctx_(ctx), spec_(spec) {}
  void variables(const std::vector<std::string>& names) override {
    column_.assign(names.size(), -1);
    for (std::size_t i = 0; i < names.size(); ++i)
      for (std::size_t k = 0; k < spec_.vars.size(); ++k)
        if (spec_.vars[k].first == names[i]) column_[i] = static_cast<int>(k);
  }
  void row(std::span<const std::optional<storage::Term>> values) override {
    ctx_.check();
    std::vector<TermId> r(spec_.vars.size(), 0);
    for (std::size_t i = 0; i < values.size() && i < column_.size(); ++i)
      if (column_[i] >= 0 && values[i])
        r[static_cast<std::size_t>(column_[i])] = ctx_.intern(*values[i]);
    rows.push_back(std::move(r));
  }
  std::vector<std::vector<TermId>> rows;

 private:
  ExecContext& ctx_;
  const ServiceSpec& spec_;
  std::vector<int> column_;
};

/// Runs one request; SILENT turns a failure into one solution binding nothing.
std::vector<std::vector<TermId>> fetch(ExecContext& ctx, const ServiceSpec& spec,
                                       const std::string& query) {
  if (!ctx.services) {
    if (spec.silent) return {std::vector<TermId>(spec.vars.size(), 0)};
    throw EvaluationError("SERVICE <" + spec.endpoint + ">: this query engine calls no endpoints");
  }
  Collect sink(ctx, spec);
  try {
    ctx.services->call(ServiceCall{spec.endpoint, query, ctx.deadline()}, sink);
  } catch (const DeadlineExceeded&) {
    throw;
  } catch (const QueryCancelled&) {
    throw;
  } catch (...) {
    if (!spec.silent) throw;
    return {std::vector<TermId>(spec.vars.size(), 0)};
  }
  ctx.checkNow();
  return std::move(sink.rows);
}

void appendTerm(std::string& out, const storage::Term& t) {
  if (t.isBlank()) {
    // A blank node cannot be sent (it would be a fresh one there): no solution can match it
    // except by accident, so the row is sent with the variable unbound and joined here.
    out += "UNDEF";
    return;
  }
  storage::appendNTriples(out, t.view());
}

class ServiceOp final : public Operator {
 public:
  explicit ServiceOp(ServiceSpec spec) : spec_(std::move(spec)) {}
  void open(ExecContext& ctx, const TermId* seed) override {
    ctx_ = &ctx;
    rows_ = fetch(ctx, spec_, spec_.text);
    seed_.assign(seed, seed + width);
    pos_ = 0;
  }
  bool next(Batch& out) override {
    out.clear();
    while (pos_ < rows_.size() && !out.full()) {
      const auto& r = rows_[pos_++];
      TermId* o = out.push(seed_.data());
      bool ok = true;
      for (std::size_t k = 0; k < spec_.vars.size() && ok; ++k) {
        TermId& slot = o[spec_.vars[k].second];
        if (r[k] == 0) continue;
        if (slot != 0 && slot != r[k]) ok = false;
        slot = r[k];
      }
      if (!ok) out.popRow();
    }
    return !out.empty();
  }
  void explain(std::string& out, int depth) const override {
    out += std::string(static_cast<std::size_t>(depth) * 2, ' ') + "Service" +
           (spec_.silent ? " silent" : "") + " <" + spec_.endpoint + ">\n";
  }

 private:
  ServiceSpec spec_;
  ExecContext* ctx_ = nullptr;
  std::vector<std::vector<TermId>> rows_;
  std::vector<TermId> seed_;
  std::size_t pos_ = 0;
};

class ServiceJoinOp final : public Operator {
 public:
  ServiceJoinOp(OperatorPtr left, ServiceSpec spec)
      : left_(std::move(left)), spec_(std::move(spec)) {}
  void open(ExecContext& ctx, const TermId* seed) override {
    ctx_ = &ctx;
    left_->open(ctx, seed);
    in_ = Batch(width);
    chunk_ = Batch(width);
    inPos_ = 0;
    leftDone_ = false;
    // The service variables the left side may bind are sent; the others only come back.
    sent_.clear();
    std::unordered_set<int> leftSlots(left_->certain.begin(), left_->certain.end());
    leftSlots.insert(left_->maybe.begin(), left_->maybe.end());
    for (std::size_t k = 0; k < spec_.vars.size(); ++k)
      if (leftSlots.count(spec_.vars[k].second)) sent_.push_back(k);
    constant_.reset();
    result_ = nullptr;
    li_ = ri_ = 0;
  }

  bool next(Batch& out) override {
    out.clear();
    while (!out.full()) {
      if (!result_ || li_ >= chunk_.rows()) {
        if (!fillChunk()) break;
        request();
      }
      join(out);
    }
    return !out.empty();
  }

  void close() override { left_->close(); }

  void explain(std::string& out, int depth) const override {
    out += std::string(static_cast<std::size_t>(depth) * 2, ' ') + "ServiceJoin" +
           (spec_.silent ? " silent" : "") + " <" + spec_.endpoint + "> (VALUES of " +
           std::to_string(kServiceBatchRows) + " outer rows a request)\n";
    left_->explain(out, depth + 1);
  }

  /// Requests sent so far (tests).
  std::size_t requests = 0;

 private:
  /// The next kServiceBatchRows left rows into chunk_; false when the left side is done.
  bool fillChunk() {
    chunk_.clear();
    while (chunk_.rows() < kServiceBatchRows) {
      if (inPos_ >= in_.rows()) {
        if (leftDone_) break;
        if (!left_->next(in_)) {
          leftDone_ = true;
          break;
        }
        inPos_ = 0;
        continue;
      }
      chunk_.push(in_.row(inPos_++));
    }
    return !chunk_.empty();
  }

  /// Sends the chunk's distinct bindings; result_ is the answer.
  void request() {
    li_ = ri_ = 0;
    if (sent_.empty()) {
      // Nothing to send: the answer is the same for every outer row, fetched once.
      if (!constant_) {
        ++requests;
        constant_ = fetch(*ctx_, spec_, spec_.text);
      }
      result_ = &*constant_;
      return;
    }
    std::string q = spec_.text + "VALUES (";
    for (std::size_t k : sent_) q += " ?" + spec_.vars[k].first;
    q += " ) {\n";
    std::unordered_set<std::string> seen;
    for (std::size_t i = 0; i < chunk_.rows(); ++i) {
      std::string line = " (";
      for (std::size_t k : sent_) {
        TermId id = chunk_.row(i)[spec_.vars[k].second];
        line += ' ';
        if (id == 0)
          line += "UNDEF";
        else
          appendTerm(line, ctx_->term(id));
      }
      line += " )\n";
      if (seen.insert(line).second) q += line;
    }
    q += "}\n";
    ++requests;
    fetched_ = fetch(*ctx_, spec_, q);
    result_ = &fetched_;
  }

  /// Joins the chunk's rows with result_ from where the last call stopped, until `out` is full.
  void join(Batch& out) {
    for (; li_ < chunk_.rows(); ++li_, ri_ = 0) {
      const TermId* l = chunk_.row(li_);
      for (; ri_ < result_->size(); ++ri_) {
        if (out.full()) return;
        const auto& r = (*result_)[ri_];
        TermId* o = out.push(l);
        bool ok = true;
        for (std::size_t k = 0; k < spec_.vars.size() && ok; ++k) {
          if (r[k] == 0) continue;
          TermId& slot = o[spec_.vars[k].second];
          if (slot != 0 && slot != r[k]) ok = false;
          slot = r[k];
        }
        if (!ok) out.popRow();
      }
      ctx_->check();
    }
  }

  OperatorPtr left_;
  ServiceSpec spec_;
  ExecContext* ctx_ = nullptr;
  Batch in_, chunk_;
  std::size_t inPos_ = 0;
  bool leftDone_ = false;
  std::vector<std::size_t> sent_;
  std::optional<std::vector<std::vector<TermId>>> constant_;
  std::vector<std::vector<TermId>> fetched_;
  const std::vector<std::vector<TermId>>* result_ = nullptr;
  std::size_t li_ = 0, ri_ = 0;
};

}  // namespace

OperatorPtr makeServiceOp(ServiceSpec spec) { return std::make_unique<ServiceOp>(std::move(spec)); }

OperatorPtr makeServiceJoinOp(OperatorPtr left, ServiceSpec spec) {
  return std::make_unique<ServiceJoinOp>(std::move(left), std::move(spec));
}

}  // namespace rkg::query::eval
