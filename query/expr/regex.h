// SPDX-License-Identifier: MIT
// XPath regular expressions (fn:matches, fn:replace) on PCRE2, with compiled patterns cached
// by (pattern, flags) so a query compiles each pattern once, not once per row.
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

namespace rkg::query::expr {

class RegexCache {
 public:
  RegexCache();
  ~RegexCache();
  RegexCache(const RegexCache&) = delete;
  RegexCache& operator=(const RegexCache&) = delete;

  /// fn:matches: nullopt for an invalid pattern or flags (flags: s m i x q).
  std::optional<bool> matches(std::string_view text, std::string_view pattern, std::string_view flags);
  /// fn:replace with $N group references and \$ \\ escapes in `replacement`; nullopt for an
  /// invalid pattern, flags or replacement, or a pattern that matches the empty string.
  std::optional<std::string> replace(std::string_view text, std::string_view pattern,
                                     std::string_view replacement, std::string_view flags);
  /// Patterns compiled so far (tests).
  std::size_t compiledCount() const { return compiles_; }

  struct Entry;

 private:
  Entry* get(std::string_view pattern, std::string_view flags);

  std::unordered_map<std::string, std::unique_ptr<Entry>> entries_;
  Entry* last_ = nullptr;
  std::size_t compiles_ = 0;
  static constexpr std::size_t kMaxEntries = 1024;
};

}  // namespace rkg::query::expr
