// SPDX-License-Identifier: MIT
// Turtle and TriG as a Graph Store client sends them: the first byte picks the syntax, the rest
// is the document, parsed by storage::parseString (the GSP path's parser, nesting limit
// included). What parses is written into a store in a transaction that is rolled back (so no
// input changes what the next one does), read back and compared term by term, and serialized
// and parsed again, which must give an isomorphic dataset. A difference aborts: a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "storage/isomorphism.h"
#include "storage/quad_store.h"
#include "storage/rdf_syntax.h"
#include "storage/rdf_writer.h"
#include "storage/term.h"

using namespace rkg::storage;

namespace {

/// One store for the process, in a temporary file; every input's writes are rolled back.
QuadStore& store() {
  static const std::string path =
      (std::filesystem::temp_directory_path() / ("rkg-turtle-fuzz-" + std::to_string(getpid())))
          .string();
  static std::unique_ptr<QuadStore> s = [] {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
    std::atexit([] {
      s.reset();
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path + suffix);
    });
    return std::make_unique<QuadStore>(path);
  }();
  return *s;
}

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "turtle_fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

std::vector<TermQuad> parse(std::string_view text, RdfSyntax syntax) {
  ParseOptions options;
  options.syntax = syntax;
  options.baseIri = "http://localhost/data";  // as the GSP path, for a request without graph
  options.blankPrefix = "b0_";
  std::vector<TermQuad> quads;
  parseString(text, options,
              [&](const TermView& s, const TermView& p, const TermView& o, const TermView& g) {
                quads.push_back(
                    {Term::fromView(s), Term::fromView(p), Term::fromView(o), Term::fromView(g)});
              });
  return quads;
}

/// The quads written into a write transaction (rolled back at its end) and read back.
void storeAndReadBack(const std::vector<TermQuad>& quads) {
  WriteTxn txn = store().write();
  std::vector<Quad> ids;
  for (const TermQuad& q : quads) {
    Quad id{txn.intern(q.subject), txn.intern(q.predicate), txn.intern(q.object), kDefaultGraph};
    if (!q.graph.value.empty()) id.g = txn.intern(q.graph);
    txn.insert(id);
    ids.push_back(id);
  }
  for (std::size_t i = 0; i < quads.size(); ++i) {
    const TermQuad& q = quads[i];
    const Quad& id = ids[i];
    if (txn.count(QuadPattern{id.s, id.p, id.o, id.g}) != 1)
      finding("a quad written is not there", toNTriples(q.subject));
    const Term terms[] = {txn.decode(id.s), txn.decode(id.p), txn.decode(id.o)};
    if (!(terms[0] == q.subject) || !(terms[1] == q.predicate) || !(terms[2] == q.object))
      finding("a term does not decode to itself", toNTriples(q.object));
    if (txn.lookup(q.object) != id.o) finding("lookup differs from intern", toNTriples(q.object));
  }
  txn.rollback();
}

/// Serialized in the same syntax and parsed again: the same dataset.
void roundTrip(const std::vector<TermQuad>& quads, RdfSyntax syntax) {
  std::string text;
  RdfWriter writer(syntax, [&](std::string_view chunk) { text.append(chunk); });
  for (const TermQuad& q : quads)
    writer.write(q.subject.view(), q.predicate.view(), q.object.view(), q.graph.view());
  writer.finish();
  std::vector<TermQuad> again;
  try {
    again = parse(text, syntax);
  } catch (const SyntaxError& e) {
    finding("the writer's output does not parse", std::string(e.what()) + "\n" + text);
  }
  std::vector<TermQuad> expected = quads;
  if (syntax == RdfSyntax::Turtle)
    for (TermQuad& q : expected) q.graph = Term{};  // Turtle has no graphs
  std::string why;
  if (!isomorphic(expected, again, &why))
    finding("the round trip changed the data", why + "\n" + text);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const RdfSyntax syntax = data[0] & 1 ? RdfSyntax::TriG : RdfSyntax::Turtle;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  std::vector<TermQuad> quads;
  try {
    quads = parse(text, syntax);
  } catch (const SyntaxError&) {
    return 0;  // refused, as it should be: a 400
  }
  storeAndReadBack(quads);
  // Isomorphism is a search over blank-node mappings: keep it to documents it answers fast.
  if (quads.size() <= 256) roundTrip(quads, syntax);
  return 0;
}
