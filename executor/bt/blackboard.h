// SPDX-License-Identifier: MIT
// Values the nodes of one tree share (object poses, image features, ...), keyed by name.
#pragma once

#include <any>
#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

#include "executor/bt/errors.h"

namespace rkg::executor::bt {

/// A typed key-value store. Any copyable type can be stored; reading checks the type.
/// Not synchronised: it belongs to the thread that ticks the tree.
class Blackboard {
 public:
  /// Stores `value` under `key`, replacing whatever was there (of any type).
  template <class T>
  void set(std::string_view key, T value) {
    auto it = entries_.find(key);
    if (it == entries_.end()) {
      entries_.emplace(std::string(key), std::any(std::move(value)));
    } else {
      it->second = std::move(value);
    }
  }

  /// The value under `key`, or nullptr if there is none or it is not a T.
  template <class T>
  const T* find(std::string_view key) const {
    auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : std::any_cast<T>(&it->second);
  }
  template <class T>
  T* find(std::string_view key) {
    auto it = entries_.find(key);
    return it == entries_.end() ? nullptr : std::any_cast<T>(&it->second);
  }

  /// The value under `key`; throws BlackboardError naming the key if it is missing or not a T.
  template <class T>
  const T& get(std::string_view key) const {
    auto it = entries_.find(key);
    if (it == entries_.end()) throwMissing(key);
    const T* value = std::any_cast<T>(&it->second);
    if (value == nullptr) throwWrongType(key, it->second.type(), typeid(T));
    return *value;
  }

  /// The value under `key`, or `fallback` if there is none or it is not a T.
  template <class T>
  T getOr(std::string_view key, T fallback) const {
    const T* value = find<T>(key);
    return value != nullptr ? *value : std::move(fallback);
  }

  bool contains(std::string_view key) const { return entries_.find(key) != entries_.end(); }
  /// The type of the value under `key`, or typeid(void) if there is none.
  const std::type_info& typeOf(std::string_view key) const;
  bool erase(std::string_view key);
  void clear() { entries_.clear(); }
  std::size_t size() const { return entries_.size(); }
  std::vector<std::string> keys() const;

 private:
  [[noreturn]] static void throwMissing(std::string_view key);
  [[noreturn]] static void throwWrongType(std::string_view key, const std::type_info& stored,
                                          const std::type_info& wanted);

  std::map<std::string, std::any, std::less<>> entries_;
};

}  // namespace rkg::executor::bt
