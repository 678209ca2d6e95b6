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

}  // namespace rkg::storage::testing
