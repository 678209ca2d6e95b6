// SPDX-License-Identifier: MIT
// UTF-8 helpers for the string functions: code-point counts and offsets, full Unicode case
// mapping (ICU, language independent as XPath requires), percent-encoding.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace rkg::query::expr {

/// Number of code points (continuation bytes are not counted).
std::size_t utf8Length(std::string_view s);
/// Byte offset of code point `index` (clamped to s.size()).
std::size_t utf8Offset(std::string_view s, std::size_t index);
/// Full Unicode case mapping (e.g. "ß" -> "SS"); ASCII strings take a fast path.
std::string toUpperCase(std::string_view s);
std::string toLowerCase(std::string_view s);
/// ASCII lower-casing (language tags).
std::string asciiLower(std::string_view s);
bool asciiEqualsIgnoreCase(std::string_view a, std::string_view b);
/// fn:encode-for-uri: every byte outside A-Z a-z 0-9 - _ . ~ as %XX (upper-case hex).
std::string encodeForUri(std::string_view s);
/// Lower-case hex of bytes.
std::string toHex(const unsigned char* data, std::size_t n);

}  // namespace rkg::query::expr
