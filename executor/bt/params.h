// SPDX-License-Identifier: MIT
// A node's parameters as written in its description (RDF literals, JSON values): name to
// lexical form, with typed readers that fail with a message naming the parameter.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace rkg::executor::bt {

class NodeParams {
 public:
  using Map = std::map<std::string, std::string, std::less<>>;

  NodeParams() = default;
  NodeParams(std::initializer_list<std::pair<const std::string, std::string>> entries)
      : entries_(entries) {}

  void set(std::string name, std::string value) { entries_[std::move(name)] = std::move(value); }
  bool has(std::string_view name) const { return entries_.find(name) != entries_.end(); }
  /// The lexical form, or nullptr if the parameter is absent.
  const std::string* find(std::string_view name) const;

  std::optional<std::string_view> getString(std::string_view name) const;
  std::string getString(std::string_view name, std::string_view fallback) const;
  /// Base-10 integers; throws BuildError if the parameter is present but not an integer.
  std::optional<std::int64_t> getInt(std::string_view name) const;
  std::int64_t getInt(std::string_view name, std::int64_t fallback) const;
  /// Decimal or scientific notation; throws BuildError if present but not a number.
  std::optional<double> getDouble(std::string_view name) const;
  double getDouble(std::string_view name, double fallback) const;
  /// "true"/"false"/"1"/"0"; throws BuildError otherwise.
  std::optional<bool> getBool(std::string_view name) const;
  bool getBool(std::string_view name, bool fallback) const;

  const Map& entries() const { return entries_; }
  bool empty() const { return entries_.empty(); }
  bool operator==(const NodeParams&) const = default;

 private:
  Map entries_;
};

}  // namespace rkg::executor::bt
