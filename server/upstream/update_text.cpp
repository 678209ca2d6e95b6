// SPDX-License-Identifier: MIT
// The outbox's rows as SPARQL 1.1 Update text.
#include "server/upstream/update_text.h"

#include <cstdio>

namespace rkg::server::upstream {

using storage::OutboxOp;
using storage::Term;
using storage::TermId;

std::string TermMapping::base() const {
  if (!skolemBase.empty()) return skolemBase;
  if (!graphPrefix.empty()) return graphPrefix + ".well-known/genid/";
  return "https://w3id.org/rkg/.well-known/genid/";
}

void appendTerm(std::string& out, const Term& t, TermId id, const TermMapping& map) {
  if (t.isBlank()) {
    char hex[24];
    std::snprintf(hex, sizeof hex, "%llx", static_cast<unsigned long long>(id));
    out += '<';
    out += map.base();
    out += hex;
    out += '>';
    return;
  }
  storage::appendNTriples(out, t.view());
}

std::string graphName(const Term& g, bool isDefault, const TermMapping& map) {
  if (isDefault)
    return map.graphPrefix.empty() ? std::string() : "<" + map.graphPrefix + "default>";
  std::string out;
  storage::appendNTriples(out, Term::iri(map.graphPrefix + g.value).view());
  return out;
}

const std::string& UpdateText::term(TermId id) {
  // A small cache: a tick's quads share their subject and graph.
  for (auto it = cache_.rbegin(); it != cache_.rend() && it - cache_.rbegin() < 8; ++it)
    if (it->first == id) return it->second;
  std::string s;
  appendTerm(s, decode_(id), id, map_);
  if (cache_.size() >= 64) cache_.erase(cache_.begin(), cache_.begin() + 32);
  cache_.emplace_back(id, std::move(s));
  return cache_.back().second;
}

void UpdateText::closeGraph() {
  if (graphOpen_ && braces_) run_ += " }";
  graphOpen_ = false;
  braces_ = false;
}

void UpdateText::closeRun() {
  if (run_.empty()) return;
  closeGraph();
  run_ += " }";
  if (!ops_.empty()) ops_ += " ;\n";
  ops_ += run_;
  run_.clear();
}

void UpdateText::openRun(OutboxOp op, TermId g) {
  if (!run_.empty() && runOp_ != op) closeRun();
  if (run_.empty()) {
    run_ = op == OutboxOp::Insert ? "INSERT DATA {" : "DELETE DATA {";
    runOp_ = op;
  }
  if (graphOpen_ && graph_ == g) return;
  closeGraph();
  graph_ = g;
  graphOpen_ = true;
  std::string name = g == storage::kDefaultGraph ? graphName(Term{}, true, map_)
                                                 : graphName(decode_(g), false, map_);
  braces_ = !name.empty();
  if (braces_) run_ += " GRAPH " + name + " {";
}

void UpdateText::addInsert(const storage::Quad& q) {
  storage::OutboxRow r;
  r.op = OutboxOp::Insert;
  r.quad = q;
  add(r);
}

void UpdateText::addOperation(const std::string& op) {
  closeRun();
  if (!ops_.empty()) ops_ += " ;\n";
  ops_ += op;
}

void UpdateText::add(const storage::OutboxRow& row) {
  const storage::Quad& q = row.quad;
  if (row.op == OutboxOp::Clear) {
    closeRun();
    std::string g = q.g == storage::kDefaultGraph ? graphName(Term{}, true, map_)
                                                  : graphName(decode_(q.g), false, map_);
    addOperation(g.empty() ? "CLEAR SILENT DEFAULT" : "CLEAR SILENT GRAPH " + g);
    return;
  }
  openRun(row.op, q.g);
  run_ += ' ';
  run_ += term(q.s);
  run_ += ' ';
  run_ += term(q.p);
  run_ += ' ';
  run_ += term(q.o);
  run_ += " .";
  ++quads_;
}

std::string UpdateText::finish() {
  closeRun();
  std::string out = std::move(ops_);
  ops_.clear();
  quads_ = 0;
  return out;
}

}  // namespace rkg::server::upstream
