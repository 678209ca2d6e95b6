// SPDX-License-Identifier: MIT
#include "query/expr/unicode.h"

#include <unicode/ustring.h>
#include <unicode/utypes.h>

#include <vector>

namespace rkg::query::expr {

std::size_t utf8Length(std::string_view s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

std::size_t utf8Offset(std::string_view s, std::size_t index) {
  std::size_t i = 0;
  while (i < s.size()) {
    if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) {
      if (index == 0) return i;
      --index;
    }
    ++i;
  }
  return s.size();
}

namespace {
bool isAscii(std::string_view s) {
  for (unsigned char c : s)
    if (c >= 0x80) return false;
  return true;
}

std::string mapCase(std::string_view s, bool upper) {
  if (isAscii(s)) {
    std::string r(s);
    for (char& c : r) {
      if (upper && c >= 'a' && c <= 'z') c = static_cast<char>(c - 32);
      if (!upper && c >= 'A' && c <= 'Z') c = static_cast<char>(c + 32);
    }
    return r;
  }
  UErrorCode err = U_ZERO_ERROR;
  int32_t len16 = 0;
  u_strFromUTF8WithSub(nullptr, 0, &len16, s.data(), static_cast<int32_t>(s.size()), 0xFFFD, nullptr, &err);
  err = U_ZERO_ERROR;
  std::vector<UChar> src(static_cast<std::size_t>(len16) + 1);
  u_strFromUTF8WithSub(src.data(), len16 + 1, &len16, s.data(), static_cast<int32_t>(s.size()), 0xFFFD, nullptr,
                       &err);
  if (U_FAILURE(err)) return std::string(s);
  std::vector<UChar> dst(static_cast<std::size_t>(len16) * 3 + 8);
  err = U_ZERO_ERROR;
  int32_t n = upper ? u_strToUpper(dst.data(), static_cast<int32_t>(dst.size()), src.data(), len16, "", &err)
                    : u_strToLower(dst.data(), static_cast<int32_t>(dst.size()), src.data(), len16, "", &err);
  if (err == U_BUFFER_OVERFLOW_ERROR) {
    dst.resize(static_cast<std::size_t>(n) + 1);
    err = U_ZERO_ERROR;
    n = upper ? u_strToUpper(dst.data(), static_cast<int32_t>(dst.size()), src.data(), len16, "", &err)
              : u_strToLower(dst.data(), static_cast<int32_t>(dst.size()), src.data(), len16, "", &err);
  }
  if (U_FAILURE(err)) return std::string(s);
  std::string out(static_cast<std::size_t>(n) * 4 + 1, '\0');
  int32_t len8 = 0;
  err = U_ZERO_ERROR;
  u_strToUTF8(out.data(), static_cast<int32_t>(out.size()), &len8, dst.data(), n, &err);
  if (U_FAILURE(err)) return std::string(s);
  out.resize(static_cast<std::size_t>(len8));
  return out;
}
}  // namespace

std::string toUpperCase(std::string_view s) { return mapCase(s, true); }
std::string toLowerCase(std::string_view s) { return mapCase(s, false); }

std::string asciiLower(std::string_view s) {
  std::string r(s);
  for (char& c : r)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c + 32);
  return r;
}

bool asciiEqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x + 32);
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y + 32);
    if (x != y) return false;
  }
  return true;
}

std::string encodeForUri(std::string_view s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  out.reserve(s.size());
  for (unsigned char c : s) {
    bool unreserved = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
                      c == '_' || c == '.' || c == '~';
    if (unreserved) {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

std::string toHex(const unsigned char* data, std::size_t n) {
  static const char* hex = "0123456789abcdef";
  std::string out(n * 2, '0');
  for (std::size_t i = 0; i < n; ++i) {
    out[2 * i] = hex[data[i] >> 4];
    out[2 * i + 1] = hex[data[i] & 15];
  }
  return out;
}

}  // namespace rkg::query::expr
