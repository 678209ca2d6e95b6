// SPDX-License-Identifier: MIT
// The net change of a write transaction, recorded for commit observers (commit_observer.h).
#pragma once

#include <cstddef>
#include <functional>
#include <unordered_set>

#include "storage/commit_observer.h"

namespace rkg::storage::detail {

struct QuadHash {
  std::size_t operator()(const Quad& q) const {
    std::uint64_t h = q.s * 0x9E3779B97F4A7C15ull;
    h ^= (q.p + 0x632BE59BD9B4E019ull) * 0xC2B2AE3D27D4EB4Full;
    h ^= (q.o + 0x165667B19E3779F9ull) * 0x27D4EB2F165667C5ull;
    h ^= (q.g + 0x85EBCA77C2B2AE63ull) * 0x9E3779B97F4A7C15ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

/// Net added and removed quads and cleared graphs since the last part was taken.
class DeltaRecorder {
 public:
  /// Quads past which a transaction reports a part before it commits.
  static constexpr std::size_t kPartQuads = std::size_t{1} << 16;

  void inserted(const Quad& q) {
    if (!removed_.erase(q)) added_.insert(q);
  }
  void erased(const Quad& q) {
    if (!added_.erase(q)) removed_.insert(q);
  }
  void cleared(TermId g, bool drop);
  bool empty() const {
    return added_.empty() && removed_.empty() && cleared_.empty() && dropped_.empty();
  }
  std::size_t size() const { return added_.size() + removed_.size(); }
  /// The part recorded so far (sorted by graph, subject, predicate, object); starts anew.
  Delta take(bool last);
  void clear();
  /// A part of this transaction was reported already (so the last one is reported even empty).
  bool reported = false;

 private:
  std::unordered_set<Quad, QuadHash> added_, removed_;
  std::vector<TermId> cleared_, dropped_;
};

}  // namespace rkg::storage::detail
