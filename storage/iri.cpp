// SPDX-License-Identifier: MIT
// RFC 3986 reference resolution and UTF-8 validation.
#include "storage/iri.h"

#include <cctype>

namespace rkg::storage {

namespace {

struct Parts {
  std::string_view scheme, authority, path, query, fragment;
  bool hasScheme = false, hasAuthority = false, hasQuery = false, hasFragment = false;
};

Parts split(std::string_view s) {
  Parts p;
  if (hasIriScheme(s)) {
    auto c = s.find(':');
    p.scheme = s.substr(0, c);
    p.hasScheme = true;
    s.remove_prefix(c + 1);
  }
  if (auto h = s.find('#'); h != std::string_view::npos) {
    p.fragment = s.substr(h + 1);
    p.hasFragment = true;
    s = s.substr(0, h);
  }
  if (auto q = s.find('?'); q != std::string_view::npos) {
    p.query = s.substr(q + 1);
    p.hasQuery = true;
    s = s.substr(0, q);
  }
  if (s.substr(0, 2) == "//") {
    s.remove_prefix(2);
    auto slash = s.find('/');
    p.authority = s.substr(0, slash);
    p.hasAuthority = true;
    s = slash == std::string_view::npos ? std::string_view() : s.substr(slash);
  }
  p.path = s;
  return p;
}

std::string removeDotSegments(std::string_view in) {
  std::string out;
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
      in = in.size() == 3 ? std::string_view("/") : in.substr(3);
      auto last = out.rfind('/');
      out.erase(last == std::string::npos ? 0 : last);
    } else if (in == "." || in == "..") {
      in = {};
    } else {
      size_t start = in[0] == '/' ? 1 : 0;
      size_t next = in.find('/', start);
      out.append(in.substr(0, next));
      in = next == std::string_view::npos ? std::string_view() : in.substr(next);
    }
  }
  return out;
}

std::string merge(const Parts& base, std::string_view ref) {
  std::string out;
  if (base.hasAuthority && base.path.empty()) {
    out.reserve(ref.size() + 1);
    out.push_back('/');
  } else if (auto slash = base.path.rfind('/'); slash != std::string_view::npos) {
    out.reserve(slash + 1 + ref.size());
    out.append(base.path.data(), slash + 1);
  }
  out.append(ref.data(), ref.size());
  return out;
}

}  // namespace

bool hasIriScheme(std::string_view iri) {
  if (iri.empty() || !std::isalpha(static_cast<unsigned char>(iri[0]))) return false;
  for (char c : iri) {
    if (c == ':') return true;
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '+' && c != '-' && c != '.')
      return false;
  }
  return false;
}

bool isAbsoluteIri(std::string_view iri) {
  if (!hasIriScheme(iri)) return false;
  for (char c : iri) {
    if (static_cast<unsigned char>(c) <= 0x20 || c == '<' || c == '>' || c == '"' || c == '{' ||
        c == '}' || c == '|' || c == '^' || c == '`' || c == '\\')
      return false;
  }
  return true;
}

std::string resolveIri(std::string_view baseIri, std::string_view refIri) {
  Parts r = split(refIri), b = split(baseIri);
  Parts t;
  std::string path;
  if (r.hasScheme) {
    t = r;
    path = removeDotSegments(r.path);
  } else {
    if (r.hasAuthority) {
      t.authority = r.authority;
      t.hasAuthority = true;
      path = removeDotSegments(r.path);
      t.query = r.query;
      t.hasQuery = r.hasQuery;
    } else {
      if (r.path.empty()) {
        path = std::string(b.path);
        if (r.hasQuery) {
          t.query = r.query;
          t.hasQuery = true;
        } else {
          t.query = b.query;
          t.hasQuery = b.hasQuery;
        }
      } else {
        path = r.path[0] == '/' ? removeDotSegments(r.path) : removeDotSegments(merge(b, r.path));
        t.query = r.query;
        t.hasQuery = r.hasQuery;
      }
      t.authority = b.authority;
      t.hasAuthority = b.hasAuthority;
    }
    t.scheme = b.scheme;
    t.hasScheme = b.hasScheme;
  }
  t.fragment = r.fragment;
  t.hasFragment = r.hasFragment;
  std::string out;
  if (t.hasScheme) {
    out.append(t.scheme);
    out += ':';
  }
  if (t.hasAuthority) {
    out += "//";
    out.append(t.authority);
  }
  out += path;
  if (t.hasQuery) {
    out += '?';
    out.append(t.query);
  }
  if (t.hasFragment) {
    out += '#';
    out.append(t.fragment);
  }
  return out;
}

bool isValidUtf8(std::string_view s) {
  const auto* p = reinterpret_cast<const unsigned char*>(s.data());
  const auto* end = p + s.size();
  while (p < end) {
    unsigned c = *p;
    if (c < 0x80) {
      ++p;
      continue;
    }
    int n = (c & 0xE0) == 0xC0 ? 1 : (c & 0xF0) == 0xE0 ? 2 : (c & 0xF8) == 0xF0 ? 3 : -1;
    if (n < 0 || end - p <= n - 1 + 0 || end - p < n + 1) return false;
    unsigned cp = c & (0x3F >> n);
    for (int i = 1; i <= n; ++i) {
      if ((p[i] & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (p[i] & 0x3F);
    }
    if ((n == 1 && cp < 0x80) || (n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000) ||
        cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
      return false;
    p += n + 1;
  }
  return true;
}

}  // namespace rkg::storage
