// SPDX-License-Identifier: MIT
// The schema graph: parse the ontology files, compare their digest with the stored one, and
// replace the graph in one transaction when they differ.
#include "executor/ontology.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string_view>
#include <utility>

#include "storage/rdf_syntax.h"
#include "storage/term.h"

namespace rkg::executor {

namespace {

using storage::Term;
using storage::TermView;

/// Bumped when the way files become triples changes, so that stores reload.
constexpr std::string_view kFormat = "rkg-ontology-1";

/// Default-namespace prefixes and what they become.
struct Rewrite {
  std::vector<std::pair<std::string, std::string>> prefixes;

  explicit Rewrite(const task::Namespaces& configured) {
    const task::Namespaces defaults;
    add(defaults.kgs, configured.kgs);
    add(defaults.kgr, configured.kgr);
    add(defaults.revt, configured.revt);
  }
  void add(const std::string& from, const std::string& to) {
    if (from != to) prefixes.emplace_back(from, to);
  }
  /// `iri` with a default namespace swapped for the configured one; the ontology IRI (the
  /// kgs namespace without its '#') follows the kgs namespace likewise.
  std::string apply(std::string_view iri) const {
    for (const auto& [from, to] : prefixes) {
      if (iri.starts_with(from)) return to + std::string(iri.substr(from.size()));
      const std::string_view bareFrom = std::string_view(from).substr(0, from.size() - 1);
      if (iri == bareFrom) {
        std::string bare = to;
        if (!bare.empty() && (bare.back() == '#' || bare.back() == '/')) bare.pop_back();
        return bare;
      }
    }
    return std::string(iri);
  }
  Term term(const TermView& v) const {
    Term t = Term::fromView(v);
    if (prefixes.empty()) return t;
    if (t.kind == storage::TermKind::Iri) {
      t.value = apply(t.value);
    } else if (t.kind == storage::TermKind::Literal &&
               t.datatype == "http://www.w3.org/2001/XMLSchema#anyURI") {
      t.value = apply(t.value);
    }
    return t;
  }
};

struct Parsed {
  std::vector<std::array<Term, 3>> triples;
  std::string digest;
};

std::string readWhole(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw OntologyError("cannot read ontology file " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Parsed parseFiles(const OntologyOptions& options, const std::string& graph) {
  const Rewrite rewrite(options.namespaces);
  Parsed out;
  // The digest covers everything that decides the graph's content: the format, the graph
  // name, the namespaces and each file's name and bytes. std::hash is only a change detector
  // here: a different standard library at worst causes one needless reload.
  std::string material(kFormat);
  for (const std::string* part :
       {&graph, &options.namespaces.kgs, &options.namespaces.kgr, &options.namespaces.revt}) {
    material += '\n';
    material += *part;
  }
  for (const std::string& name : options.files) {
    const std::filesystem::path path = std::filesystem::path(options.directory) / name;
    const std::string text = readWhole(path);
    material += '\n' + name + '\n' + std::to_string(text.size()) + '\n' + text;
    storage::ParseOptions parse{storage::RdfSyntax::Turtle, "file:///rkg/ontology/" + name,
                                "ontology-" + name + "-"};
    try {
      storage::parseString(
          text, parse,
          [&](const TermView& s, const TermView& p, const TermView& o, const TermView&) {
            out.triples.push_back({rewrite.term(s), rewrite.term(p), rewrite.term(o)});
          });
    } catch (const storage::SyntaxError& e) {
      throw OntologyError(path.string() + ":" + std::to_string(e.line) + ":" +
                          std::to_string(e.column) + ": " + e.what());
    }
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016zx", std::hash<std::string>{}(material));
  out.digest = std::string(kFormat) + "-" + std::to_string(material.size()) + "-" + hex;
  return out;
}

/// The digest the graph holds, if any.
std::optional<std::string> storedDigest(const storage::Snapshot& snap, const Term& graph,
                                        const Term& predicate) {
  const auto g = snap.lookup(graph);
  const auto p = snap.lookup(predicate);
  if (!g || !p) return std::nullopt;
  storage::QuadPattern pattern;
  pattern.s = *g;
  pattern.p = *p;
  pattern.g = *g;
  auto cursor = snap.scan(pattern);
  storage::Quad q;
  if (!cursor.next(q)) return std::nullopt;
  return snap.decode(q.o).value;
}

std::uint64_t graphSize(const storage::Snapshot& snap, const Term& graph) {
  const auto g = snap.lookup(graph);
  if (!g) return 0;
  storage::QuadPattern pattern;
  pattern.g = *g;
  return snap.count(pattern);
}

}  // namespace

std::string ontologyGraph(const task::Namespaces& namespaces) {
  return namespaces.graphs + "ontology";
}

OntologyLoad loadOntology(storage::QuadStore& store, const OntologyOptions& options) {
  OntologyLoad result;
  result.graph = ontologyGraph(options.namespaces);
  const Parsed parsed = parseFiles(options, result.graph);
  result.digest = parsed.digest;
  const Term graph = Term::iri(result.graph);
  const Term digestP = Term::iri(options.namespaces.kgs + "sourceDigest");
  {
    auto snap = store.read();
    if (storedDigest(snap, graph, digestP) == parsed.digest) {
      result.triples = graphSize(snap, graph);
      return result;
    }
  }
  auto txn = store.write();
  // Another process may have loaded the same files meanwhile.
  if (storedDigest(txn, graph, digestP) != parsed.digest) {
    const storage::TermId g = txn.intern(graph);
    txn.clearGraph(g, false);
    txn.createGraph(g);
    for (const auto& [s, p, o] : parsed.triples)
      txn.insert({txn.intern(s), txn.intern(p), txn.intern(o), g});
    txn.insert({g, txn.intern(digestP), txn.intern(Term::literal(parsed.digest)), g});
    result.written = true;
  }
  result.triples = graphSize(txn, graph);
  txn.commit();
  return result;
}

}  // namespace rkg::executor
