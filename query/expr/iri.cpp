// SPDX-License-Identifier: MIT
#include "query/expr/iri.h"

namespace rkg::query::expr {

namespace {

struct Parts {
  std::string_view scheme, authority, path, query, fragment;
  bool hasScheme = false, hasAuthority = false, hasQuery = false, hasFragment = false;
};

Parts split(std::string_view s) {
  Parts p;
  std::size_t i = 0;
  if (hasIriScheme(s)) {
    std::size_t c = s.find(':');
    p.scheme = s.substr(0, c);
    p.hasScheme = true;
    i = c + 1;
  }
  if (s.substr(i, 2) == "//") {
    std::size_t a = i + 2;
    std::size_t e = s.find_first_of("/?#", a);
    if (e == std::string_view::npos) e = s.size();
    p.authority = s.substr(a, e - a);
    p.hasAuthority = true;
    i = e;
  }
  std::size_t e = s.find_first_of("?#", i);
  if (e == std::string_view::npos) e = s.size();
  p.path = s.substr(i, e - i);
  i = e;
  if (i < s.size() && s[i] == '?') {
    std::size_t f = s.find('#', i);
    if (f == std::string_view::npos) f = s.size();
    p.query = s.substr(i + 1, f - i - 1);
    p.hasQuery = true;
    i = f;
  }
  if (i < s.size() && s[i] == '#') {
    p.fragment = s.substr(i + 1);
    p.hasFragment = true;
  }
  return p;
}

std::string removeDotSegments(std::string_view in) {
  std::string out;
  std::string input(in);
  std::size_t i = 0;
  while (i < input.size()) {
    std::string_view rest = std::string_view(input).substr(i);
    if (rest.substr(0, 3) == "../") {
      i += 3;
    } else if (rest.substr(0, 2) == "./") {
      i += 2;
    } else if (rest.substr(0, 3) == "/./") {
      i += 2;
    } else if (rest == "/.") {
      input.replace(i, 2, "/");
    } else if (rest.substr(0, 4) == "/../") {
      i += 3;
      std::size_t k = out.rfind('/');
      out.erase(k == std::string::npos ? 0 : k);
    } else if (rest == "/..") {
      input.replace(i, 3, "/");
      std::size_t k = out.rfind('/');
      out.erase(k == std::string::npos ? 0 : k);
    } else if (rest == "." || rest == "..") {
      i = input.size();
    } else {
      std::size_t start = i;
      if (input[i] == '/') ++i;
      std::size_t next = input.find('/', i);
      if (next == std::string::npos) next = input.size();
      out.append(input, start, next - start);
      i = next;
    }
  }
  return out;
}

std::string compose(std::string_view scheme, bool hasAuthority, std::string_view authority, std::string_view path,
                    bool hasQuery, std::string_view query, bool hasFragment, std::string_view fragment) {
  std::string r;
  r.reserve(scheme.size() + authority.size() + path.size() + query.size() + fragment.size() + 8);
  r += scheme;
  r += ':';
  if (hasAuthority) {
    r += "//";
    r += authority;
  }
  r += path;
  if (hasQuery) {
    r += '?';
    r += query;
  }
  if (hasFragment) {
    r += '#';
    r += fragment;
  }
  return r;
}

}  // namespace

bool hasIriScheme(std::string_view s) {
  if (s.empty()) return false;
  auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (!alpha(s[0])) return false;
  for (std::size_t i = 1; i < s.size(); ++i) {
    char c = s[i];
    if (c == ':') return true;
    if (!(alpha(c) || (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.')) return false;
  }
  return false;
}

bool isValidIriChars(std::string_view s) {
  for (unsigned char c : s) {
    if (c <= 0x20 || c == '<' || c == '>' || c == '"' || c == '{' || c == '}' || c == '|' || c == '^' ||
        c == '`' || c == '\\')
      return false;
  }
  return true;
}

std::optional<std::string> resolveIri(std::string_view base, std::string_view ref) {
  Parts r = split(ref);
  if (r.hasScheme)
    return compose(r.scheme, r.hasAuthority, r.authority, removeDotSegments(r.path), r.hasQuery, r.query,
                   r.hasFragment, r.fragment);
  if (!hasIriScheme(base)) return std::nullopt;
  Parts b = split(base);
  if (r.hasAuthority)
    return compose(b.scheme, true, r.authority, removeDotSegments(r.path), r.hasQuery, r.query, r.hasFragment,
                   r.fragment);
  if (r.path.empty()) {
    return compose(b.scheme, b.hasAuthority, b.authority, b.path, r.hasQuery || b.hasQuery,
                   r.hasQuery ? r.query : b.query, r.hasFragment, r.fragment);
  }
  std::string path;
  if (r.path[0] == '/') {
    path = removeDotSegments(r.path);
  } else {
    std::string merged;
    if (b.hasAuthority && b.path.empty()) {
      merged = "/";
      merged += r.path;
    } else {
      std::size_t k = b.path.rfind('/');
      if (k != std::string_view::npos) merged.assign(b.path.substr(0, k + 1));
      merged += r.path;
    }
    path = removeDotSegments(merged);
  }
  return compose(b.scheme, b.hasAuthority, b.authority, path, r.hasQuery, r.query, r.hasFragment, r.fragment);
}

}  // namespace rkg::query::expr
