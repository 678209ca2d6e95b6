// SPDX-License-Identifier: MIT
// IRI()/URI() helpers over the storage layer's RFC 3986 resolver (one implementation).
#include "query/expr/iri.h"

#include "storage/iri.h"

namespace rkg::query::expr {

bool hasIriScheme(std::string_view s) { return storage::hasIriScheme(s); }

bool isValidIriChars(std::string_view s) {
  for (unsigned char c : s) {
    if (c <= 0x20 || c == '<' || c == '>' || c == '"' || c == '{' || c == '}' || c == '|' ||
        c == '^' || c == '`' || c == '\\')
      return false;
  }
  return true;
}

std::optional<std::string> resolveIri(std::string_view base, std::string_view ref) {
  if (storage::hasIriScheme(ref)) return storage::resolveIri(ref, ref);
  if (!storage::hasIriScheme(base)) return std::nullopt;
  return storage::resolveIri(base, ref);
}

}  // namespace rkg::query::expr
