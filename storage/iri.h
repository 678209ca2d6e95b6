// SPDX-License-Identifier: MIT
// IRI reference resolution (RFC 3986 §5.2) and Unicode checks shared by the RDF and SPARQL parsers.
#pragma once

#include <string>
#include <string_view>

namespace rkg::storage {

/// True when `iri` begins with a scheme ("http:", "urn:", ...), i.e. is not relative.
bool hasIriScheme(std::string_view iri);

/// True when `iri` is an absolute IRI as an IRIREF may hold it: a scheme, and none of the
/// characters IRIREF excludes (controls, space, <>"{}|^`\). The check for IRIs a client names
/// (graph IRIs of a request, task and object names).
bool isAbsoluteIri(std::string_view iri);

/// Resolves the reference `ref` against the absolute `base` (RFC 3986 §5.2.2, with
/// remove_dot_segments). A `ref` with a scheme is returned with its dot segments removed.
std::string resolveIri(std::string_view base, std::string_view ref);

/// True when `s` is well-formed UTF-8 without surrogate code points (U+D800..U+DFFF).
bool isValidUtf8(std::string_view s);

}  // namespace rkg::storage
