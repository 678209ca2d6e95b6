// SPDX-License-Identifier: MIT
// Reading W3C test manifests through rkg's own Turtle parser.
#include "tests/conformance/sparql/manifest.h"

#include <algorithm>
#include <memory>

#include "storage/rdf_syntax.h"

namespace fs = std::filesystem;

namespace rkg::conformance {

using storage::Term;
using storage::TermView;

std::string fileUrl(const fs::path& p) {
  return "file://" + fs::absolute(p).lexically_normal().string();
}

fs::path urlToPath(std::string_view url) {
  if (url.rfind("file://", 0) == 0) url.remove_prefix(7);
  return fs::path(std::string(url));
}

std::string ManifestGraph::key(const Term& t) { return t.isBlank() ? "_:" + t.value : t.value; }

ManifestGraph::ManifestGraph(const fs::path& file) {
  std::string base = fileUrl(file);
  const std::string type = std::string(storage::vocab::kRdfType);
  const std::string manifestClass = std::string(kMf) + "Manifest";
  storage::parseFile(file.string(), storage::ParseOptions{storage::RdfSyntax::Turtle, base, ""},
                     [&](const TermView& s, const TermView& p, const TermView& o, const TermView&) {
                       Term subject = Term::fromView(s);
                       if (p.value == type && o.value == manifestClass) document_ = subject;
                       bySubject_[key(subject)].emplace(std::string(p.value), Term::fromView(o));
                     });
  if (document_.value.empty()) document_ = Term::iri(base);
}

std::vector<Term> ManifestGraph::objects(const Term& subject, std::string_view predicate) const {
  std::vector<Term> out;
  auto it = bySubject_.find(key(subject));
  if (it == bySubject_.end()) return out;
  auto [lo, hi] = it->second.equal_range(std::string(predicate));
  for (auto i = lo; i != hi; ++i) out.push_back(i->second);
  return out;
}

std::optional<Term> ManifestGraph::object(const Term& subject, std::string_view predicate) const {
  auto v = objects(subject, predicate);
  if (v.empty()) return std::nullopt;
  return v.front();
}

std::vector<Term> ManifestGraph::list(const Term& head) const {
  std::vector<Term> out;
  const std::string rdf(storage::vocab::kRdf);
  Term cur = head;
  for (std::size_t guard = 0; guard < 100000; ++guard) {
    if (cur.isIri() && cur.value == rdf + "nil") break;
    auto first = object(cur, rdf + "first");
    auto rest = object(cur, rdf + "rest");
    if (!first || !rest) break;
    out.push_back(*first);
    cur = *rest;
  }
  return out;
}

ManifestSet::ManifestSet(const fs::path& path) {
  fs::path file = fs::is_directory(path) ? path / "manifest.ttl" : path;
  load(file);
}

void ManifestSet::load(const fs::path& file) {
  fs::path canonical = fs::weakly_canonical(file);
  if (std::find(seen_.begin(), seen_.end(), canonical) != seen_.end()) return;
  seen_.push_back(canonical);
  graphs_.push_back(std::make_unique<ManifestGraph>(canonical));
  const ManifestGraph& g = *graphs_.back();
  const Term& doc = g.documentNode();

  ManifestFile mf;
  mf.path = canonical;
  if (auto label = g.object(doc, std::string(kRdfs) + "label")) mf.label = label->value;
  for (const Term& entriesHead : g.objects(doc, std::string(kMf) + "entries")) {
    for (const Term& t : g.list(entriesHead)) {
      TestEntry e;
      e.node = t;
      e.manifest = canonical;
      e.graph = &g;
      if (auto ty = g.object(t, storage::vocab::kRdfType)) e.type = ty->value;
      if (auto n = g.object(t, std::string(kMf) + "name")) e.name = n->value;
      if (auto a = g.object(t, std::string(kDawgt) + "approval")) e.approval = a->value;
      e.action = g.object(t, std::string(kMf) + "action");
      e.result = g.object(t, std::string(kMf) + "result");
      mf.tests.push_back(std::move(e));
    }
  }
  std::vector<fs::path> includes;
  for (const Term& head : g.objects(doc, std::string(kMf) + "include"))
    for (const Term& inc : g.list(head))
      if (inc.isIri()) includes.push_back(urlToPath(inc.value));
  files_.push_back(std::move(mf));
  for (const auto& inc : includes) load(inc);
}

}  // namespace rkg::conformance
