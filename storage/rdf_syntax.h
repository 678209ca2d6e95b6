// SPDX-License-Identifier: MIT
// Reading and writing the RDF 1.1 syntaxes (N-Triples, N-Quads, Turtle, TriG) through serd.
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>

#include "storage/error.h"  // SyntaxError
#include "storage/term.h"

namespace rkg::storage {

enum class RdfSyntax { NTriples, NQuads, Turtle, TriG };

/// The syntax a file name's extension names (.nt .nq .ttl .trig), if any.
std::optional<RdfSyntax> syntaxFromExtension(std::string_view path);
/// The syntax a short name names ("nt", "ntriples", "nq", "ttl", "turtle", "trig"), if any.
std::optional<RdfSyntax> syntaxFromName(std::string_view name);
/// The syntax a media type names (application/n-triples, text/turtle, ...), if any.
std::optional<RdfSyntax> syntaxFromMediaType(std::string_view mediaType);
std::string_view mediaType(RdfSyntax syntax);

/// ParseOptions::maxNestingDepth's default: far deeper than real documents nest, and ~540 KiB
/// of serd's stack (it takes ~550 bytes a level of [ ], ~330 of ( ); a thread has 8 MiB).
inline constexpr unsigned kDefaultMaxNestingDepth = 1000;

struct ParseOptions {
  RdfSyntax syntax = RdfSyntax::Turtle;
  /// Base IRI for resolving relative IRIs (empty: none; a relative IRI is then an error).
  std::string baseIri;
  /// Prepended to every blank-node label so that labels are scoped to one document.
  std::string blankPrefix;
  /// Turtle and TriG: the deepest nesting of `[ ]`, `( )` and `{ }` accepted (serd parses
  /// them recursively: 30,000 levels overflow a thread's stack). Deeper input is refused
  /// with a SyntaxError naming the limit, before serd reads the bracket that passes it.
  unsigned maxNestingDepth = kDefaultMaxNestingDepth;
};

/// Receives each parsed statement. `graph` has an empty value for the default graph.
/// The views are valid only during the call.
using StatementSink = std::function<void(const TermView& subject, const TermView& predicate,
                                         const TermView& object, const TermView& graph)>;

/// Parses a whole document; throws SyntaxError at the first error (statements already
/// delivered to the sink must then be discarded by the caller: loads are all-or-nothing).
/// Returns the number of statements delivered.
std::uint64_t parseFile(const std::string& path, const ParseOptions& options,
                        const StatementSink& sink);
std::uint64_t parseString(std::string_view text, const ParseOptions& options,
                          const StatementSink& sink);
std::uint64_t parseStream(std::FILE* file, const std::string& name, const ParseOptions& options,
                          const StatementSink& sink);

}  // namespace rkg::storage
