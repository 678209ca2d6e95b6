// SPDX-License-Identifier: MIT
// Helpers for storage tests: temporary store files and parsing inline Turtle/TriG.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "storage/isomorphism.h"
#include "storage/quad_store.h"
#include "storage/rdf_syntax.h"

namespace rkg::storage::testing {

/// A fresh database path under the system temp folder, removed (with WAL files) at scope exit.
class TempDb {
 public:
  TempDb() {
    static int n = 0;
    path_ = (std::filesystem::temp_directory_path() /
             ("rkg-test-" + std::to_string(::getpid()) + "-" + std::to_string(n++) + ".db"))
                .string();
    remove();
  }
  ~TempDb() { remove(); }
  const std::string& path() const { return path_; }

 private:
  void remove() {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      std::filesystem::remove(path_ + suffix);
  }
  std::string path_;
};

inline std::vector<TermQuad> parseQuads(std::string_view text, RdfSyntax syntax = RdfSyntax::TriG) {
  std::vector<TermQuad> out;
  parseString(
      text, ParseOptions{syntax, "http://example.org/", ""},
      [&](const TermView& s, const TermView& p, const TermView& o, const TermView& g) {
        out.push_back({Term::fromView(s), Term::fromView(p), Term::fromView(o), Term::fromView(g)});
      });
  return out;
}

/// Every quad of the store, decoded.
inline std::vector<TermQuad> allQuads(const Snapshot& txn) {
  std::vector<TermQuad> out;
  QuadCursor c = txn.scan({});
  Quad q;
  while (c.next(q)) {
    out.push_back({txn.decode(q.s), txn.decode(q.p), txn.decode(q.o),
                   q.g == kDefaultGraph ? Term{} : txn.decode(q.g)});
  }
  return out;
}

/// The pattern of one of the 64 scan shapes: bit 0 binds s, 1 p, 2 o, 3 g (from `probe`),
/// bit 4 asks for named graphs only, bit 5 restricts the object to `range`.
inline QuadPattern shapePattern(unsigned mask, const Quad& probe, std::pair<TermId, TermId> range) {
  QuadPattern pat;
  if (mask & 1) pat.s = probe.s;
  if (mask & 2) pat.p = probe.p;
  if (mask & 4) pat.o = probe.o;
  if (mask & 8) pat.g = probe.g;
  pat.namedGraphsOnly = mask & 16;
  if (mask & 32) pat.objectRange = range;
  return pat;
}

}  // namespace rkg::storage::testing
