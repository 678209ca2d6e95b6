// SPDX-License-Identifier: MIT
// Results format names, media types and Accept-header negotiation.
#include "query/results/format.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>

namespace rkg::query::results {

namespace {

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

std::string toLower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = lower(c);
  return out;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (lower(a[i]) != lower(b[i])) return false;
  return true;
}

bool isSpace(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && isSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
  return s;
}

/// Splits `s` on `sep` outside double-quoted strings.
std::vector<std::string_view> splitOutsideQuotes(std::string_view s, char sep) {
  std::vector<std::string_view> parts;
  bool quoted = false;
  std::size_t start = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (quoted) {
      if (c == '\\' && i + 1 < s.size()) {
        ++i;
      } else if (c == '"') {
        quoted = false;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == sep) {
      parts.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  parts.push_back(s.substr(start));
  return parts;
}

std::string unquote(std::string_view v) {
  if (v.size() >= 2 && v.front() == '"' && v.back() == '"') {
    std::string out;
    for (std::size_t i = 1; i + 1 < v.size(); ++i) {
      if (v[i] == '\\' && i + 2 < v.size()) ++i;
      out += v[i];
    }
    return out;
  }
  return std::string(v);
}

/// Parses "type/subtype;a=b" (no q handling); false when malformed.
bool parseMediaType(std::string_view text, MediaRange& out, bool allowQ) {
  auto parts = splitOutsideQuotes(text, ';');
  std::string_view full = trim(parts[0]);
  if (full.empty()) return false;
  std::size_t slash = full.find('/');
  if (slash == std::string_view::npos) {
    if (full != "*") return false;
    out.type = "*";
    out.subtype = "*";
  } else {
    std::string_view type = trim(full.substr(0, slash));
    std::string_view subtype = trim(full.substr(slash + 1));
    if (type.empty() || subtype.empty()) return false;
    if (type == "*" && subtype != "*") return false;
    out.type = toLower(type);
    out.subtype = toLower(subtype);
  }
  for (std::size_t i = 1; i < parts.size(); ++i) {
    std::string_view p = trim(parts[i]);
    if (p.empty()) continue;
    std::size_t eq = p.find('=');
    std::string name = toLower(trim(p.substr(0, eq)));
    std::string value =
        eq == std::string_view::npos ? std::string() : unquote(trim(p.substr(eq + 1)));
    if (allowQ && name == "q") {
      char* end = nullptr;
      double q = std::strtod(value.c_str(), &end);
      if (value.empty() || end != value.c_str() + value.size() || !(q >= 0)) q = 0;
      out.q = std::clamp(q, 0.0, 1.0);
      // Parameters after q are accept-extensions, not media-type parameters.
      break;
    }
    out.params.emplace_back(std::move(name), toLower(value));
  }
  return true;
}

/// How specifically `range` matches `candidate`: -1 when it does not match at all.
int specificity(const MediaRange& range, const MediaRange& candidate) {
  int score;
  if (range.type == "*") {
    score = 100;
  } else if (range.type != candidate.type) {
    return -1;
  } else if (range.subtype == "*") {
    score = 200;
  } else if (range.subtype != candidate.subtype) {
    return -1;
  } else {
    score = 300;
  }
  // A range parameter the candidate also carries must agree; parameters the candidate does
  // not state are not held against it (servers ignore e.g. charset on these types).
  // (No structured binding: clang 14 cannot capture one in the lambda.)
  for (const auto& param : range.params) {
    auto it = std::find_if(candidate.params.begin(), candidate.params.end(),
                           [&](const auto& p) { return p.first == param.first; });
    if (it == candidate.params.end()) continue;
    if (it->second != param.second) return -1;
    ++score;
  }
  return score;
}

struct Match {
  double q = 0;
  int specificity = -1;
};

Match bestMatch(const std::vector<MediaRange>& ranges, std::string_view mediaType) {
  MediaRange candidate;
  if (!parseMediaType(mediaType, candidate, false)) return {};
  Match best;
  for (const MediaRange& r : ranges) {
    int s = specificity(r, candidate);
    if (s > best.specificity) best = {r.q, s};
  }
  return best;
}

bool blank(std::string_view s) { return trim(s).empty(); }

constexpr std::array<std::string_view, 7> kResultMediaTypes = {"application/sparql-results+json",
                                                               "application/sparql-results+xml",
                                                               "text/csv",
                                                               "text/tab-separated-values",
                                                               "application/json",
                                                               "application/xml",
                                                               "text/xml"};

}  // namespace

std::string_view mediaType(Format format) {
  switch (format) {
    case Format::Json:
      return "application/sparql-results+json";
    case Format::Xml:
      return "application/sparql-results+xml";
    case Format::Csv:
      return "text/csv";
    case Format::Tsv:
      return "text/tab-separated-values";
  }
  return {};
}

std::string_view shortName(Format format) {
  switch (format) {
    case Format::Json:
      return "json";
    case Format::Xml:
      return "xml";
    case Format::Csv:
      return "csv";
    case Format::Tsv:
      return "tsv";
  }
  return {};
}

std::string_view fileExtension(Format format) {
  switch (format) {
    case Format::Json:
      return ".srj";
    case Format::Xml:
      return ".srx";
    case Format::Csv:
      return ".csv";
    case Format::Tsv:
      return ".tsv";
  }
  return {};
}

std::optional<Format> formatFromName(std::string_view name) {
  name = trim(name);
  if (iequals(name, "json") || iequals(name, "srj")) return Format::Json;
  if (iequals(name, "xml") || iequals(name, "srx")) return Format::Xml;
  if (iequals(name, "csv")) return Format::Csv;
  if (iequals(name, "tsv")) return Format::Tsv;
  return std::nullopt;
}

std::optional<Format> formatFromMediaType(std::string_view type) {
  MediaRange m;
  if (!parseMediaType(type, m, false)) return std::nullopt;
  std::string full = m.type + "/" + m.subtype;
  if (full == "application/sparql-results+json" || full == "application/json") return Format::Json;
  if (full == "application/sparql-results+xml" || full == "application/xml" || full == "text/xml")
    return Format::Xml;
  if (full == "text/csv") return Format::Csv;
  if (full == "text/tab-separated-values") return Format::Tsv;
  return std::nullopt;
}

std::optional<Format> formatFromExtension(std::string_view path) {
  std::size_t dot = path.rfind('.');
  std::size_t slash = path.find_last_of("/\\");
  if (dot == std::string_view::npos || (slash != std::string_view::npos && dot < slash))
    return std::nullopt;
  std::string_view ext = path.substr(dot + 1);
  if (iequals(ext, "srj") || iequals(ext, "json")) return Format::Json;
  if (iequals(ext, "srx") || iequals(ext, "xml")) return Format::Xml;
  if (iequals(ext, "csv")) return Format::Csv;
  if (iequals(ext, "tsv")) return Format::Tsv;
  return std::nullopt;
}

std::optional<Format> parseFormat(std::string_view nameOrType) {
  if (nameOrType.find('/') != std::string_view::npos) return formatFromMediaType(nameOrType);
  return formatFromName(nameOrType);
}

std::vector<MediaRange> parseAccept(std::string_view acceptHeader) {
  std::vector<MediaRange> ranges;
  for (std::string_view part : splitOutsideQuotes(acceptHeader, ',')) {
    if (blank(part)) continue;
    MediaRange r;
    if (parseMediaType(part, r, true)) ranges.push_back(std::move(r));
  }
  return ranges;
}

double quality(std::string_view acceptHeader, std::string_view type) {
  if (blank(acceptHeader)) return 1.0;
  Match m = bestMatch(parseAccept(acceptHeader), type);
  return m.specificity < 0 ? 0.0 : m.q;
}

std::optional<std::string_view> negotiate(std::string_view acceptHeader,
                                          std::span<const std::string_view> candidates) {
  if (candidates.empty()) return std::nullopt;
  if (blank(acceptHeader)) return candidates.front();
  std::vector<MediaRange> ranges = parseAccept(acceptHeader);
  // A header with no valid range at all is treated as absent rather than as "nothing".
  if (ranges.empty()) return candidates.front();
  std::optional<std::string_view> chosen;
  Match chosenMatch;
  for (std::string_view c : candidates) {
    Match m = bestMatch(ranges, c);
    if (m.specificity < 0 || m.q <= 0) continue;
    if (!chosen || m.q > chosenMatch.q ||
        (m.q == chosenMatch.q && m.specificity > chosenMatch.specificity)) {
      chosen = c;
      chosenMatch = m;
    }
  }
  return chosen;
}

std::span<const std::string_view> resultMediaTypes() { return kResultMediaTypes; }

std::optional<Format> negotiateFormat(std::string_view acceptHeader) {
  auto chosen = negotiate(acceptHeader, resultMediaTypes());
  if (!chosen) return std::nullopt;
  return formatFromMediaType(*chosen);
}

}  // namespace rkg::query::results
