// SPDX-License-Identifier: MIT
// RFC 3986 reference resolution (§5.2) for BASE and relative IRIs in queries.
#pragma once

#include <string>
#include <string_view>

namespace rkg::query::parse {

/// True when `iri` has a scheme (is absolute in the RFC 3986 sense, fragments allowed).
bool hasScheme(std::string_view iri);

/// Resolves `ref` against the absolute `base` (RFC 3986 §5.2.2, strict). If `base` is empty
/// the reference is returned unchanged.
std::string resolveIri(std::string_view base, std::string_view ref);

}  // namespace rkg::query::parse
