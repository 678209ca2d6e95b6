// SPDX-License-Identifier: MIT
// Typed readers of node parameters.
#include "executor/bt/params.h"

#include <charconv>
#include <system_error>

#include "executor/bt/errors.h"

namespace rkg::executor::bt {
namespace {

[[noreturn]] void throwBad(std::string_view name, std::string_view expected,
                           std::string_view value) {
  throw BuildError("parameter '" + std::string(name) + "' must be " + std::string(expected) +
                   ", got '" + std::string(value) + "'");
}

template <class T>
bool parseWhole(std::string_view text, T& out) {
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, out);
  return ec == std::errc{} && ptr == end && !text.empty();
}

}  // namespace

const std::string* NodeParams::find(std::string_view name) const {
  auto it = entries_.find(name);
  return it == entries_.end() ? nullptr : &it->second;
}

std::optional<std::string_view> NodeParams::getString(std::string_view name) const {
  const std::string* v = find(name);
  if (v == nullptr) return std::nullopt;
  return std::string_view(*v);
}

std::string NodeParams::getString(std::string_view name, std::string_view fallback) const {
  const std::string* v = find(name);
  return v != nullptr ? *v : std::string(fallback);
}

std::optional<std::int64_t> NodeParams::getInt(std::string_view name) const {
  const std::string* v = find(name);
  if (v == nullptr) return std::nullopt;
  std::string_view text = *v;
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  std::int64_t out = 0;
  if (!parseWhole(text, out)) throwBad(name, "an integer", *v);
  return out;
}

std::int64_t NodeParams::getInt(std::string_view name, std::int64_t fallback) const {
  return getInt(name).value_or(fallback);
}

std::optional<double> NodeParams::getDouble(std::string_view name) const {
  const std::string* v = find(name);
  if (v == nullptr) return std::nullopt;
  std::string_view text = *v;
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double out = 0;
  if (!parseWhole(text, out)) throwBad(name, "a number", *v);
  return out;
}

double NodeParams::getDouble(std::string_view name, double fallback) const {
  return getDouble(name).value_or(fallback);
}

std::optional<bool> NodeParams::getBool(std::string_view name) const {
  const std::string* v = find(name);
  if (v == nullptr) return std::nullopt;
  if (*v == "true" || *v == "1") return true;
  if (*v == "false" || *v == "0") return false;
  throwBad(name, "true or false", *v);
}

bool NodeParams::getBool(std::string_view name, bool fallback) const {
  return getBool(name).value_or(fallback);
}

}  // namespace rkg::executor::bt
