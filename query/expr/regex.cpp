// SPDX-License-Identifier: MIT
#define PCRE2_CODE_UNIT_WIDTH 8
#include "query/expr/regex.h"

#include <pcre2.h>

namespace rkg::query::expr {

struct RegexCache::Entry {
  std::string pattern;
  std::string flags;
  pcre2_code* code = nullptr;  // null: invalid pattern or flags
  pcre2_match_data* md = nullptr;
  bool matchesEmpty = false;
  std::uint32_t groups = 0;
  ~Entry() {
    if (md) pcre2_match_data_free(md);
    if (code) pcre2_code_free(code);
  }
};

RegexCache::RegexCache() = default;
RegexCache::~RegexCache() = default;

RegexCache::Entry* RegexCache::get(std::string_view pattern, std::string_view flags) {
  if (last_ && last_->pattern == pattern && last_->flags == flags) return last_;
  std::string key(flags);
  key += '\x01';
  key += pattern;
  auto it = entries_.find(key);
  if (it != entries_.end()) return last_ = it->second.get();
  if (entries_.size() >= kMaxEntries) {
    entries_.clear();
    last_ = nullptr;
  }
  auto e = std::make_unique<Entry>();
  e->pattern = pattern;
  e->flags = flags;
  ++compiles_;
  std::uint32_t opts = PCRE2_UTF | PCRE2_UCP | PCRE2_MATCH_INVALID_UTF;
  bool ok = true, multiline = false;
  for (char c : flags) {
    switch (c) {
      case 's': opts |= PCRE2_DOTALL; break;
      case 'm': opts |= PCRE2_MULTILINE; multiline = true; break;
      case 'i': opts |= PCRE2_CASELESS; break;
      case 'x': opts |= PCRE2_EXTENDED; break;
      case 'q': opts |= PCRE2_LITERAL; break;
      default: ok = false;
    }
  }
  if (!multiline) opts |= PCRE2_DOLLAR_ENDONLY;
  if ((opts & PCRE2_LITERAL) && (opts & PCRE2_EXTENDED)) opts &= ~PCRE2_EXTENDED;  // q wins over x
  if ((opts & PCRE2_LITERAL)) opts &= ~(PCRE2_DOTALL | PCRE2_MULTILINE | PCRE2_DOLLAR_ENDONLY | PCRE2_UCP);
  if (ok) {
    int err = 0;
    PCRE2_SIZE off = 0;
    e->code = pcre2_compile(reinterpret_cast<PCRE2_SPTR>(pattern.data()), pattern.size(), opts, &err, &off, nullptr);
    if (e->code) {
      pcre2_jit_compile(e->code, PCRE2_JIT_COMPLETE);
      e->md = pcre2_match_data_create_from_pattern(e->code, nullptr);
      pcre2_pattern_info(e->code, PCRE2_INFO_CAPTURECOUNT, &e->groups);
      int rc = pcre2_match(e->code, reinterpret_cast<PCRE2_SPTR>(""), 0, 0, 0, e->md, nullptr);
      e->matchesEmpty = rc >= 0;
    }
  }
  Entry* raw = e.get();
  entries_.emplace(std::move(key), std::move(e));
  return last_ = raw;
}

std::optional<bool> RegexCache::matches(std::string_view text, std::string_view pattern, std::string_view flags) {
  Entry* e = get(pattern, flags);
  if (!e->code) return std::nullopt;
  int rc = pcre2_match(e->code, reinterpret_cast<PCRE2_SPTR>(text.data()), text.size(), 0, 0, e->md, nullptr);
  if (rc >= 0) return true;
  if (rc == PCRE2_ERROR_NOMATCH) return false;
  return std::nullopt;
}

std::optional<std::string> RegexCache::replace(std::string_view text, std::string_view pattern,
                                               std::string_view replacement, std::string_view flags) {
  Entry* e = get(pattern, flags);
  if (!e->code || e->matchesEmpty) return std::nullopt;
  bool literal = flags.find('q') != std::string_view::npos;
  // Validate the replacement once per call (XPath: '\' only before '\' or '$'; '$' before a digit).
  if (!literal) {
    for (std::size_t i = 0; i < replacement.size(); ++i) {
      char c = replacement[i];
      if (c == '\\') {
        if (i + 1 >= replacement.size() || (replacement[i + 1] != '\\' && replacement[i + 1] != '$'))
          return std::nullopt;
        ++i;
      } else if (c == '$') {
        if (i + 1 >= replacement.size() || replacement[i + 1] < '0' || replacement[i + 1] > '9') return std::nullopt;
      }
    }
  }
  std::string out;
  out.reserve(text.size());
  PCRE2_SIZE offset = 0, last = 0;
  const auto* subject = reinterpret_cast<PCRE2_SPTR>(text.data());
  while (offset <= text.size()) {
    int rc = pcre2_match(e->code, subject, text.size(), offset, 0, e->md, nullptr);
    if (rc == PCRE2_ERROR_NOMATCH) break;
    if (rc < 0) return std::nullopt;
    PCRE2_SIZE* ov = pcre2_get_ovector_pointer(e->md);
    PCRE2_SIZE start = ov[0], end = ov[1];
    if (start == end) return std::nullopt;  // a zero-length match is an error in fn:replace
    out.append(text.substr(last, start - last));
    if (literal) {
      out += replacement;
    } else {
      for (std::size_t i = 0; i < replacement.size(); ++i) {
        char c = replacement[i];
        if (c == '\\') {
          out += replacement[++i];
        } else if (c == '$') {
          std::uint32_t g = static_cast<std::uint32_t>(replacement[++i] - '0');
          while (i + 1 < replacement.size() && replacement[i + 1] >= '0' && replacement[i + 1] <= '9' &&
                 g * 10 + static_cast<std::uint32_t>(replacement[i + 1] - '0') <= e->groups) {
            g = g * 10 + static_cast<std::uint32_t>(replacement[++i] - '0');
          }
          if (g <= e->groups && g < static_cast<std::uint32_t>(rc) && ov[2 * g] != PCRE2_UNSET)
            out.append(text.substr(ov[2 * g], ov[2 * g + 1] - ov[2 * g]));
        } else {
          out += c;
        }
      }
    }
    last = offset = end;
  }
  out.append(text.substr(last));
  return out;
}

}  // namespace rkg::query::expr
