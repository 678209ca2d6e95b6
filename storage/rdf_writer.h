// SPDX-License-Identifier: MIT
// Streaming serialization of statements as N-Triples, N-Quads, Turtle or TriG.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "storage/rdf_syntax.h"
#include "storage/term.h"

namespace rkg::storage {

/// Writes statements to an output callback in chunks. N-Triples and N-Quads are written
/// line by line; Turtle and TriG through serd with prefixes and abbreviation, which reads best
/// when statements arrive grouped by graph and subject. Turtle and N-Triples drop the graph.
class RdfWriter {
 public:
  using Output = std::function<void(std::string_view)>;
  using Prefixes = std::vector<std::pair<std::string, std::string>>;

  RdfWriter(RdfSyntax syntax, Output out, const Prefixes& prefixes = {});
  ~RdfWriter();
  RdfWriter(const RdfWriter&) = delete;
  RdfWriter& operator=(const RdfWriter&) = delete;

  /// `graph` with an empty value is the default graph.
  void write(const TermView& subject, const TermView& predicate, const TermView& object,
             const TermView& graph = {});
  /// Ends the document and flushes everything to the output.
  void finish();

 private:
  struct Serd;
  void flush();

  RdfSyntax syntax_;
  Output out_;
  std::string buf_;
  std::unique_ptr<Serd> serd_;
  bool finished_ = false;
};

}  // namespace rkg::storage
