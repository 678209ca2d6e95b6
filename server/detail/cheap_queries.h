// SPDX-License-Identifier: MIT
// A lock-free memo of the queries that ran cheaply last time, and of their answer's shape.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace rkg::server::detail {

/// Remembers, per query key (a hash of its text and dataset), that its last run was cheap and
/// the shape of its answer (a small number, below 4). A fixed table of slots: a key evicts
/// whatever shared its slot, so memory stays bounded and nothing is allocated or locked.
class CheapQueries {
 public:
  static constexpr std::size_t kSlots = 4096;

  /// The shape remembered for `key`, or nullopt when the key is not known to be cheap.
  std::optional<unsigned> find(std::uint64_t key) const {
    std::uint64_t v = slots_[key % kSlots].load(std::memory_order_relaxed);
    if (v == 0 || (v & ~kShapeMask) != tag(key)) return std::nullopt;
    return static_cast<unsigned>(v & kShapeMask);
  }
  void add(std::uint64_t key, unsigned shape) {
    slots_[key % kSlots].store(tag(key) | (shape & kShapeMask), std::memory_order_relaxed);
  }
  void remove(std::uint64_t key) {
    auto& slot = slots_[key % kSlots];
    std::uint64_t v = slot.load(std::memory_order_relaxed);
    if ((v & ~kShapeMask) == tag(key)) slot.compare_exchange_strong(v, 0);
  }

 private:
  static constexpr std::uint64_t kShapeMask = 3;
  /// The key's bits that the slot keeps; never 0 (0 marks an empty slot).
  static std::uint64_t tag(std::uint64_t key) {
    std::uint64_t t = key & ~kShapeMask;
    return t == 0 ? kShapeMask + 1 : t;
  }
  std::array<std::atomic<std::uint64_t>, kSlots> slots_{};
};

}  // namespace rkg::server::detail
