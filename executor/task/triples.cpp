// SPDX-License-Identifier: MIT
// The in-memory triple set used to read and build task graphs.
#include "executor/task/triples.h"

#include <algorithm>

#include "executor/task/task_graph.h"

namespace rkg::executor::task {

using storage::Term;

void TripleSet::add(Term s, Term p, Term o) {
  bySubject_.emplace(s, triples_.size());
  triples_.push_back({std::move(s), std::move(p), std::move(o)});
}

void TripleSet::addIri(std::string_view s, std::string_view p, std::string_view o) {
  add(Term::iri(s), Term::iri(p), Term::iri(o));
}

void TripleSet::addLiteral(std::string_view s, std::string_view p, std::string_view lexical,
                           std::string_view datatype) {
  add(Term::iri(s), Term::iri(p), Term::literal(lexical, datatype));
}

std::vector<const Term*> TripleSet::objects(const Term& s, std::string_view p) const {
  std::vector<const Term*> out;
  auto [lo, hi] = bySubject_.equal_range(s);
  std::vector<std::size_t> rows;
  for (auto it = lo; it != hi; ++it) rows.push_back(it->second);
  std::sort(rows.begin(), rows.end());
  for (std::size_t r : rows) {
    const Triple& t = triples_[r];
    if (t.p.isIri() && t.p.value == p) out.push_back(&t.o);
  }
  return out;
}

const Term* TripleSet::object(const Term& s, std::string_view p) const {
  auto all = objects(s, p);
  if (all.empty()) return nullptr;
  for (const Term* o : all)
    if (!(*o == *all.front()))
      throw TaskGraphError(s.value, "has more than one <" + std::string(p) + ">");
  return all.front();
}

std::vector<const Term*> TripleSet::subjects(std::string_view p, const Term& o) const {
  std::vector<const Term*> out;
  for (const Triple& t : triples_)
    if (t.p.value == p && t.o == o) out.push_back(&t.s);
  return out;
}

std::vector<const Triple*> TripleSet::about(const Term& s) const {
  std::vector<const Triple*> out;
  auto [lo, hi] = bySubject_.equal_range(s);
  for (auto it = lo; it != hi; ++it) out.push_back(&triples_[it->second]);
  std::sort(out.begin(), out.end());
  return out;
}

TripleSet TripleSet::fromGraph(const storage::Snapshot& snapshot, storage::TermId graph) {
  TripleSet out;
  storage::QuadPattern pattern;
  pattern.g = graph;
  auto cursor = snapshot.scan(pattern);
  storage::Quad q;
  std::map<storage::TermId, Term> cache;
  auto decode = [&](storage::TermId id) -> const Term& {
    auto it = cache.find(id);
    if (it == cache.end()) it = cache.emplace(id, snapshot.decode(id)).first;
    return it->second;
  };
  while (cursor.next(q)) out.add(decode(q.s), decode(q.p), decode(q.o));
  return out;
}

std::vector<Triple> TripleSet::sorted() const {
  std::vector<Triple> out = triples_;
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace rkg::executor::task
