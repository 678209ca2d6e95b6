// SPDX-License-Identifier: MIT
// W3C SPARQL 1.1 Update conformance: syntax tests through the parser, evaluation tests through
// server/update on a fresh store each, compared with the expected dataset up to blank nodes.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "query/parse/parser.h"
#include "query/update/engine_evaluator.h"
#include "query/update/update.h"
#include "storage/isomorphism.h"
#include "storage/rdf_syntax.h"
#include "tests/conformance/sparql/manifest.h"

namespace fs = std::filesystem;
using namespace rkg;
using conformance::kMf;
using conformance::kRdfs;
using conformance::kUt;
using storage::Term;

namespace {

struct GraphFile {
  fs::path file;
  std::string name;  // empty: the default graph
};

/// ut:data and ut:graphData of an action or result node.
std::vector<GraphFile> graphFiles(const conformance::TestEntry& t, const Term& node) {
  std::vector<GraphFile> out;
  for (const auto& d : t.graph->objects(node, std::string(kUt) + "data"))
    out.push_back({conformance::urlToPath(d.value), ""});
  for (const auto& gd : t.graph->objects(node, std::string(kUt) + "graphData")) {
    auto g = t.graph->object(gd, std::string(kUt) + "graph");
    auto label = t.graph->object(gd, std::string(kRdfs) + "label");
    if (g) out.push_back({conformance::urlToPath(g->value), label ? label->value : g->value});
  }
  return out;
}

std::vector<storage::TermQuad> readQuads(const std::vector<GraphFile>& files) {
  std::vector<storage::TermQuad> quads;
  int n = 0;
  for (const auto& f : files) {
    storage::ParseOptions po;
    po.syntax = storage::syntaxFromExtension(f.file.string()).value_or(storage::RdfSyntax::Turtle);
    po.baseIri = conformance::fileUrl(f.file);
    po.blankPrefix = "f" + std::to_string(n++) + "_";
    storage::parseFile(f.file.string(), po,
                       [&](const storage::TermView& s, const storage::TermView& p,
                           const storage::TermView& o, const storage::TermView&) {
                         quads.push_back({Term::fromView(s), Term::fromView(p), Term::fromView(o),
                                          f.name.empty() ? Term::iri("") : Term::iri(f.name)});
                       });
  }
  return quads;
}

/// Runs one evaluation test; returns "" on success, else why it failed.
std::string runEvaluation(const conformance::TestEntry& t, const fs::path& work) {
  auto request = t.graph->object(*t.action, std::string(kUt) + "request");
  if (!request) return "no ut:request";
  fs::remove_all(work);
  fs::create_directories(work);
  std::string why;
  {
    storage::QuadStore store((work / "s.db").string());
    auto evaluator = query::update::makeEngineEvaluator();
    {
      auto txn = store.write();
      for (const auto& q : readQuads(graphFiles(t, *t.action))) {
        storage::TermId g = q.graph.value.empty() ? storage::kDefaultGraph : txn.intern(q.graph);
        txn.insert({txn.intern(q.subject), txn.intern(q.predicate), txn.intern(q.object), g});
      }
      txn.commit();
    }
    fs::path rq = conformance::urlToPath(request->value);
    std::string text;
    {
      std::FILE* f = std::fopen(rq.c_str(), "rb");
      if (!f) return "cannot read " + rq.string();
      char buf[4096];
      for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
      std::fclose(f);
    }
    query::parse::Options po;
    po.baseIri = request->value;
    query::update::UpdateOptions uo;
    uo.evaluator = evaluator.get();
    uo.blankPrefix = "u_";
    uo.loadDir = fs::path(t.manifest).parent_path().string();
    bool failed = false;
    try {
      auto parsed = query::parse::parseUpdate(text, po);
      auto txn = store.write();
      query::update::execute(txn, parsed, uo);
      txn.commit();
    } catch (const std::exception& e) {
      failed = true;
      why = e.what();
    }
    // A test whose expected result is the unchanged dataset may expect a failure; the
    // manifests mark no such case among approved tests, so any failure is a failure.
    if (failed) return "update failed: " + why;
    std::vector<storage::TermQuad> actual;
    auto snap = store.read();
    auto cursor = snap.scan(storage::QuadPattern{});
    for (storage::Quad q; cursor.next(q);)
      actual.push_back({snap.decode(q.s), snap.decode(q.p), snap.decode(q.o),
                        q.g == storage::kDefaultGraph ? Term::iri("") : snap.decode(q.g)});
    auto expected = readQuads(graphFiles(t, *t.result));
    if (!storage::isomorphic(expected, actual, &why)) return "result differs: " + why;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MANIFEST [--min-pass N] [--verbose]\n", argv[0]);
    return 2;
  }
  int minPass = 0;
  bool verbose = false;
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--min-pass" && i + 1 < argc) minPass = std::stoi(argv[++i]);
    if (a == "--verbose") verbose = true;
  }
  conformance::ManifestSet set(argv[1]);
  const std::string approved = "http://www.w3.org/2001/sw/DataAccess/tests/test-dawg#Approved";
  fs::path work = fs::temp_directory_path() / ("rkg_w3c_update_" + std::to_string(::getpid()));
  int evalPass = 0, evalFail = 0, synPass = 0, synFail = 0;
  for (const auto& file : set.files())
    for (const auto& t : file.tests) {
      if (t.approval != approved) continue;
      std::string type = t.type.substr(t.type.find('#') + 1);
      if (type == "UpdateEvaluationTest" && t.action && t.result) {
        std::string why;
        try {
          why = runEvaluation(t, work);
        } catch (const std::exception& e) {
          why = std::string("error: ") + e.what();
        }
        (why.empty() ? evalPass : evalFail)++;
        if (!why.empty() || verbose)
          std::cout << (why.empty() ? "PASS " : "FAIL ") << t.node.value
                    << (why.empty() ? "" : ": " + why) << "\n";
      } else if (type == "PositiveUpdateSyntaxTest11" || type == "NegativeUpdateSyntaxTest11") {
        bool positive = type[0] == 'P';
        bool parsed = true;
        try {
          fs::path p = conformance::urlToPath(t.action->value);
          std::string text;
          std::FILE* f = std::fopen(p.c_str(), "rb");
          if (!f) throw std::runtime_error("cannot read");
          char buf[4096];
          for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) text.append(buf, n);
          std::fclose(f);
          query::parse::Options po;
          po.baseIri = t.action->value;
          query::parse::parseUpdate(text, po);
        } catch (const std::exception&) {
          parsed = false;
        }
        bool ok = parsed == positive;
        (ok ? synPass : synFail)++;
        if (!ok)
          std::cout << "FAIL " << t.node.value << ": syntax "
                    << (positive ? "rejected" : "accepted") << "\n";
      }
    }
  fs::remove_all(work);
  std::cout << "update evaluation: " << evalPass << " pass, " << evalFail
            << " fail; update syntax: " << synPass << " pass, " << synFail << " fail\n";
  return evalPass + synPass >= minPass && (minPass > 0 || evalFail + synFail == 0) ? 0 : 1;
}
