// SPDX-License-Identifier: MIT
// SPARQL query results formats: names, media types, file extensions and HTTP content
// negotiation (Accept headers with q-values and wildcards).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rkg::query::results {

/// The four SPARQL 1.1 query results formats.
enum class Format { Json, Xml, Csv, Tsv };

/// The registered media type: application/sparql-results+json, application/sparql-results+xml,
/// text/csv, text/tab-separated-values.
std::string_view mediaType(Format format);
/// The short name: json, xml, csv, tsv.
std::string_view shortName(Format format);
/// The usual file extension with its dot: .srj, .srx, .csv, .tsv.
std::string_view fileExtension(Format format);

/// A short name (json, xml, csv, tsv, srj, srx; case-insensitive), if it names a format.
std::optional<Format> formatFromName(std::string_view name);
/// A media type, parameters allowed ("text/csv; charset=utf-8"). Besides the registered
/// types this accepts application/json, application/xml and text/xml as aliases.
std::optional<Format> formatFromMediaType(std::string_view mediaType);
/// A file name by its extension: .srj .json .srx .xml .csv .tsv.
std::optional<Format> formatFromExtension(std::string_view path);
/// A short name or a media type, whichever `nameOrType` is.
std::optional<Format> parseFormat(std::string_view nameOrType);

/// One media range of an Accept header.
struct MediaRange {
  std::string type;     ///< lower-cased, "*" for a wildcard
  std::string subtype;  ///< lower-cased, "*" for a wildcard
  double q = 1.0;
  /// Parameters other than q, lower-cased names, e.g. {"charset","utf-8"}.
  std::vector<std::pair<std::string, std::string>> params;
};

/// Parses an Accept header (RFC 9110 §12.5.1). Malformed ranges are skipped; q-values are
/// clamped to [0, 1]; a malformed q counts as 0.
std::vector<MediaRange> parseAccept(std::string_view acceptHeader);

/// The quality the Accept header gives `mediaType`: that of the most specific matching range
/// (exact type/subtype beats type/*, which beats */*; among equally specific ranges, more
/// matching parameters win), 0 when none matches. An empty header accepts everything (q=1).
double quality(std::string_view acceptHeader, std::string_view mediaType);

/// Picks the candidate media type the client prefers: highest q first, then the candidate
/// whose matching range is the more specific (an explicit type beats a wildcard), then the
/// candidate listed first (server preference). Returns nullopt when the header accepts none
/// of them (HTTP 406); an empty or blank header picks the first candidate.
std::optional<std::string_view> negotiate(std::string_view acceptHeader,
                                          std::span<const std::string_view> candidates);

/// The media types a SELECT/ASK answer can be sent as, in server preference order (the four
/// registered types first, then the aliases application/json, application/xml, text/xml).
std::span<const std::string_view> resultMediaTypes();

/// negotiate() over resultMediaTypes(), mapped to a format; nullopt means 406.
std::optional<Format> negotiateFormat(std::string_view acceptHeader);

}  // namespace rkg::query::results
