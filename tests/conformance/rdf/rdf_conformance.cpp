// SPDX-License-Identifier: MIT
// W3C RDF 1.1 syntax test runner: reads any manifest (or folder with manifest.ttl) and runs
// its positive, negative and evaluation tests through rkg's parser, with per-suite counts.
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "storage/isomorphism.h"
#include "storage/rdf_syntax.h"

namespace fs = std::filesystem;
using namespace rkg::storage;

namespace {

constexpr std::string_view kMf = "http://www.w3.org/2001/sw/DataAccess/tests/test-manifest#";
constexpr std::string_view kRdft = "http://www.w3.org/ns/rdftest#";

std::string key(const TermView& t) {
  return t.kind == TermKind::Blank ? "_:" + std::string(t.value) : std::string(t.value);
}

/// A manifest as subject -> predicate -> objects.
struct Graph {
  std::map<std::string, std::multimap<std::string, Term>> bySubject;

  std::vector<Term> objects(const std::string& s, std::string_view p) const {
    std::vector<Term> out;
    auto it = bySubject.find(s);
    if (it == bySubject.end()) return out;
    auto [lo, hi] = it->second.equal_range(std::string(p));
    for (auto i = lo; i != hi; ++i) out.push_back(i->second);
    return out;
  }
  std::optional<Term> object(const std::string& s, std::string_view p) const {
    auto v = objects(s, p);
    if (v.empty()) return std::nullopt;
    return v.front();
  }
  std::vector<Term> list(Term head) const {
    std::vector<Term> out;
    const std::string nil = std::string(vocab::kRdf) + "nil";
    while (!(head.isIri() && head.value == nil)) {
      auto first = object(key(head.view()), std::string(vocab::kRdf) + "first");
      auto rest = object(key(head.view()), std::string(vocab::kRdf) + "rest");
      if (!first || !rest) break;
      out.push_back(*first);
      head = *rest;
    }
    return out;
  }
};

std::string fileUrl(const fs::path& p) {
  return "file://" + fs::absolute(p).lexically_normal().string();
}

fs::path urlToPath(const std::string& url) {
  return url.rfind("file://", 0) == 0 ? fs::path(url.substr(7)) : fs::path(url);
}

std::vector<TermQuad> load(const fs::path& file, const std::string& base) {
  auto syntax = syntaxFromExtension(file.string());
  std::vector<TermQuad> quads;
  parseFile(file.string(), ParseOptions{syntax.value_or(RdfSyntax::Turtle), base, ""},
            [&](const TermView& s, const TermView& p, const TermView& o, const TermView& g) {
              quads.push_back(
                  {Term::fromView(s), Term::fromView(p), Term::fromView(o), Term::fromView(g)});
            });
  return quads;
}

struct Counts {
  int passed = 0, failed = 0, skipped = 0;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::cerr << "usage: rkg_rdf_conformance MANIFEST_OR_FOLDER...\n"
                 "Runs the W3C RDF 1.1 syntax tests of each manifest; prints counts per suite.\n";
    return argc < 2 ? 2 : 0;
  }
  Counts total;
  std::vector<std::string> failures, skips;
  for (int a = 1; a < argc; ++a) {
    fs::path manifest = argv[a];
    if (fs::is_directory(manifest)) manifest /= "manifest.ttl";
    std::string suite = manifest.parent_path().filename().string();
    Graph g;
    std::string manifestUrl = fileUrl(manifest);
    try {
      parseFile(manifest.string(), ParseOptions{RdfSyntax::Turtle, manifestUrl, ""},
                [&](const TermView& s, const TermView& p, const TermView& o, const TermView&) {
                  g.bySubject[key(s)].emplace(std::string(p.value), Term::fromView(o));
                });
    } catch (const SyntaxError& e) {
      std::cerr << manifest << ": cannot read manifest: " << e.what() << "\n";
      return 2;
    }
    auto entries = g.object(manifestUrl, std::string(kMf) + "entries");
    auto testBase = g.object(manifestUrl, std::string(kMf) + "assumedTestBase");
    if (!entries) {
      std::cerr << manifest << ": no mf:entries\n";
      return 2;
    }
    Counts counts;
    for (const Term& test : g.list(*entries)) {
      std::string id = key(test.view());
      auto type = g.object(id, std::string(vocab::kRdfType));
      auto action = g.object(id, std::string(kMf) + "action");
      auto result = g.object(id, std::string(kMf) + "result");
      const std::string name = suite + " " + test.value.substr(test.value.find('#') + 1);
      if (!type || !action) {
        // Counted and listed, never dropped silently.
        ++counts.skipped;
        skips.push_back(name + ": no " + std::string(!type ? "rdf:type" : "mf:action"));
        continue;
      }
      std::string t = type->value.substr(kRdft.size());
      fs::path actionPath = urlToPath(action->value);
      // Evaluation tests resolve relative IRIs against the test's published location.
      std::string base =
          testBase ? testBase->value + actionPath.filename().string() : action->value;
      bool negative = t.find("Negative") != std::string::npos;
      bool eval = t.find("Eval") != std::string::npos && !negative;
      if (eval && !result) {
        ++counts.skipped;
        skips.push_back(name + " (" + t + "): no mf:result to compare with");
        continue;
      }
      bool ok = false;
      std::string why;
      try {
        auto got = load(actionPath, base);
        if (negative) {
          why = "parsed, but the test expects a syntax error";
        } else if (eval) {
          auto expected = load(urlToPath(result->value), base);
          ok = isomorphic(expected, got, &why);
        } else {
          ok = true;
        }
      } catch (const SyntaxError& e) {
        ok = negative;
        if (!ok) why = std::string("unexpected error: ") + e.what();
      }
      if (ok) {
        ++counts.passed;
      } else {
        ++counts.failed;
        failures.push_back(name + " (" + t + "): " + why);
      }
    }
    std::cout << suite << ": " << counts.passed << " passed, " << counts.failed << " failed, "
              << counts.skipped << " skipped\n";
    total.passed += counts.passed;
    total.failed += counts.failed;
    total.skipped += counts.skipped;
  }
  for (const auto& s : skips) std::cout << "SKIP " << s << "\n";
  for (const auto& f : failures) std::cout << "FAIL " << f << "\n";
  std::cout << total.passed << " passed, " << total.failed << " failed, " << total.skipped
            << " skipped\n";
  return total.failed == 0 ? 0 : 1;
}
