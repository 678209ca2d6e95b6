// SPDX-License-Identifier: MIT
#include "query/parse/iri.h"

namespace rkg::query::parse {

namespace {

struct Parts {
  std::string_view scheme, authority, path, query, fragment;
  bool hasScheme = false, hasAuthority = false, hasQuery = false, hasFragment = false;
};

Parts split(std::string_view s) {
  Parts p;
  std::size_t i = 0;
  if (hasScheme(s)) {
    std::size_t c = s.find(':');
    p.scheme = s.substr(0, c);
    p.hasScheme = true;
    i = c + 1;
  }
  if (s.substr(i, 2) == "//") {
    std::size_t end = s.find_first_of("/?#", i + 2);
    if (end == std::string_view::npos) end = s.size();
    p.authority = s.substr(i + 2, end - i - 2);
    p.hasAuthority = true;
    i = end;
  }
  std::size_t end = s.find_first_of("?#", i);
  if (end == std::string_view::npos) end = s.size();
  p.path = s.substr(i, end - i);
  i = end;
  if (i < s.size() && s[i] == '?') {
    end = s.find('#', i);
    if (end == std::string_view::npos) end = s.size();
    p.query = s.substr(i + 1, end - i - 1);
    p.hasQuery = true;
    i = end;
  }
  if (i < s.size() && s[i] == '#') {
    p.fragment = s.substr(i + 1);
    p.hasFragment = true;
  }
  return p;
}

// RFC 3986 §5.2.4
std::string removeDotSegments(std::string_view in) {
  std::string out;
  out.reserve(in.size());
  while (!in.empty()) {
    if (in.substr(0, 3) == "../") {
      in.remove_prefix(3);
    } else if (in.substr(0, 2) == "./") {
      in.remove_prefix(2);
    } else if (in.substr(0, 3) == "/./") {
      in.remove_prefix(2);
    } else if (in == "/.") {
      in = "/";
    } else if (in.substr(0, 4) == "/../" || in == "/..") {
      if (in.size() == 3)
        in = "/";
      else
        in.remove_prefix(3);
      std::size_t slash = out.rfind('/');
      out.resize(slash == std::string::npos ? 0 : slash);
      if (in.empty()) break;
    } else if (in == "." || in == "..") {
      in = {};
    } else {
      std::size_t start = in[0] == '/' ? 1 : 0;
      std::size_t next = in.find('/', start);
      if (next == std::string_view::npos) next = in.size();
      out.append(in.substr(0, next));
      in.remove_prefix(next);
    }
  }
  return out;
}

}  // namespace

bool hasScheme(std::string_view iri) {
  if (iri.empty()) return false;
  char c0 = iri[0];
  if (!((c0 >= 'a' && c0 <= 'z') || (c0 >= 'A' && c0 <= 'Z'))) return false;
  for (std::size_t i = 1; i < iri.size(); ++i) {
    char c = iri[i];
    if (c == ':') return true;
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
          c == '+' || c == '-' || c == '.'))
      return false;
  }
  return false;
}

std::string resolveIri(std::string_view base, std::string_view ref) {
  if (base.empty()) return std::string(ref);
  Parts r = split(ref);
  if (r.hasScheme) {
    std::string out;
    out.reserve(ref.size());
    out.append(r.scheme).append(":");
    if (r.hasAuthority) out.append("//").append(r.authority);
    out += removeDotSegments(r.path);
    if (r.hasQuery) out.append("?").append(r.query);
    if (r.hasFragment) out.append("#").append(r.fragment);
    return out;
  }
  Parts b = split(base);
  std::string out;
  out.reserve(base.size() + ref.size());
  out.append(b.scheme).append(":");
  if (r.hasAuthority) {
    out.append("//").append(r.authority);
    out += removeDotSegments(r.path);
    if (r.hasQuery) out.append("?").append(r.query);
  } else {
    if (b.hasAuthority) out.append("//").append(b.authority);
    if (r.path.empty()) {
      out.append(b.path);
      if (r.hasQuery)
        out.append("?").append(r.query);
      else if (b.hasQuery)
        out.append("?").append(b.query);
    } else {
      if (r.path[0] == '/') {
        out += removeDotSegments(r.path);
      } else {
        // merge (§5.2.3)
        std::string merged;
        if (b.hasAuthority && b.path.empty()) {
          merged = "/";
          merged.append(r.path);
        } else {
          std::size_t slash = b.path.rfind('/');
          if (slash != std::string_view::npos) merged.append(b.path.substr(0, slash + 1));
          merged.append(r.path);
        }
        out += removeDotSegments(merged);
      }
      if (r.hasQuery) out.append("?").append(r.query);
    }
  }
  if (r.hasFragment) out.append("#").append(r.fragment);
  return out;
}

}  // namespace rkg::query::parse
