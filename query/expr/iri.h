// SPDX-License-Identifier: MIT
// RFC 3986 reference resolution (§5.2) for IRI()/URI() and anyone else who needs it.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace rkg::query::expr {

/// True when `s` has a scheme ("http:", "urn:"): an absolute IRI (a fragment is allowed).
bool hasIriScheme(std::string_view s);
/// Resolves `ref` against `base`. An absolute `ref` comes back with dot segments removed;
/// a relative one needs an absolute base (nullopt otherwise).
std::optional<std::string> resolveIri(std::string_view base, std::string_view ref);
/// No character that an IRIREF forbids (space, controls, <>"{}|^`\).
bool isValidIriChars(std::string_view s);

}  // namespace rkg::query::expr
