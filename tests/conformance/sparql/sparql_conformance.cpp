// SPDX-License-Identifier: MIT
// W3C SPARQL 1.1 conformance runner: takes manifests or folders, follows mf:include, runs every
// test whose type it has a handler for, and prints pass/fail/skip counts per folder.
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "query/algebra/algebra.h"
#include "query/parse/parser.h"
#include "tests/conformance/sparql/manifest.h"

namespace fs = std::filesystem;
using namespace rkg::conformance;

namespace {

enum class Status { Pass, Fail, Skip };

struct Outcome {
  Status status;
  std::string message;
};

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A syntax test: the input is the action file; the parser is chosen by its extension (.ru is an
// update even where the manifest uses a query test type), else by the test type.
Outcome runSyntaxTest(const TestEntry& t, bool positive, bool updateType) {
  if (!t.action || !t.action->isIri()) return {Status::Fail, "test has no mf:action file"};
  fs::path file = urlToPath(t.action->value);
  std::string ext = file.extension().string();
  bool update = ext == ".ru" ? true : ext == ".rq" ? false : updateType;
  std::string text;
  try {
    text = readFile(file);
  } catch (const std::exception& e) {
    return {Status::Fail, e.what()};
  }
  rkg::query::parse::Options options;
  options.baseIri = t.action->value;
  try {
    if (update) {
      rkg::query::parse::parseUpdate(text, options);
    } else {
      rkg::query::parse::parseQuery(text, options);
    }
  } catch (const rkg::query::ParseError& e) {
    if (positive) return {Status::Fail, std::string("rejected: ") + e.what()};
    return {Status::Pass, {}};
  }
  if (!positive) return {Status::Fail, "accepted, but the test expects a syntax error"};
  return {Status::Pass, {}};
}

using Handler = std::function<Outcome(const TestEntry&)>;

// Until the evaluation engine exists, an evaluation test is skipped, but its query or update
// must still parse and translate to the algebra: a rejection there is a definite failure.
Outcome parseEvaluationInput(const TestEntry& t) {
  const std::string reason = "needs evaluation engine";
  if (!t.action || !t.graph) return {Status::Skip, reason};
  std::optional<rkg::storage::Term> input = t.graph->object(*t.action, std::string(kQt) + "query");
  bool update = false;
  if (!input) {
    input = t.graph->object(*t.action, std::string(kUt) + "request");
    update = input.has_value();
  }
  if (!input || !input->isIri()) return {Status::Skip, reason};
  fs::path file = urlToPath(input->value);
  rkg::query::parse::Options options;
  options.baseIri = input->value;
  try {
    std::string text = readFile(file);
    if (update) {
      rkg::query::algebra::translate(rkg::query::parse::parseUpdate(text, options));
    } else {
      rkg::query::algebra::translate(rkg::query::parse::parseQuery(text, options));
    }
  } catch (const std::exception& e) {
    return {Status::Fail, "the test's " + std::string(update ? "update" : "query") +
                              " does not parse: " + e.what()};
  }
  return {Status::Skip, reason + " (input parses)"};
}

/// Test types the runner executes. Evaluation tests get real handlers here once the
/// evaluation engine exists; meanwhile their inputs are parsed; everything else is skipped.
std::map<std::string, Handler> handlers() {
  std::map<std::string, Handler> h;
  auto syntax = [&](std::string_view local, bool positive, bool update) {
    h[std::string(kMf) + std::string(local)] = [positive, update](const TestEntry& t) {
      return runSyntaxTest(t, positive, update);
    };
  };
  syntax("PositiveSyntaxTest11", true, false);
  syntax("NegativeSyntaxTest11", false, false);
  syntax("PositiveUpdateSyntaxTest11", true, true);
  syntax("NegativeUpdateSyntaxTest11", false, true);
  syntax("PositiveSyntaxTest", true, false);
  syntax("NegativeSyntaxTest", false, false);
  for (std::string_view local :
       {"QueryEvaluationTest", "UpdateEvaluationTest", "CSVResultFormatTest"})
    h[std::string(kMf) + std::string(local)] = parseEvaluationInput;
  return h;
}

std::string skipReason(std::string_view type) {
  auto local = type.substr(type.find_last_of("#/") + 1);
  if (local == "ProtocolTest" || local == "GraphStoreProtocolTest" ||
      local == "ServiceDescriptionTest")
    return "needs an HTTP endpoint";
  return "needs evaluation engine";
}

std::string shortType(std::string_view type) {
  if (type.rfind(kMf, 0) == 0) return "mf:" + std::string(type.substr(kMf.size()));
  return std::string(type);
}

struct Counts {
  int pass = 0, fail = 0, skip = 0;
};

int usage() {
  std::cerr << "usage: rkg_sparql_conformance [--no-skip-list] MANIFEST_OR_FOLDER...\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  bool listSkips = true;
  std::vector<fs::path> inputs;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--no-skip-list") {
      listSkips = false;
    } else if (a.rfind("--", 0) == 0) {
      return usage();
    } else {
      inputs.emplace_back(a);
    }
  }
  if (inputs.empty()) return usage();

  auto table = handlers();
  std::map<std::string, Counts> perFolder;
  std::vector<std::string> folderOrder;
  std::vector<std::string> failures, skips;
  Counts total;
  for (const auto& input : inputs) {
    std::unique_ptr<ManifestSet> set;
    try {
      set = std::make_unique<ManifestSet>(input);
    } catch (const std::exception& e) {
      std::cerr << "error: cannot read manifest " << input << ": " << e.what() << "\n";
      return 2;
    }
    for (const auto& mf : set->files()) {
      std::string folder = mf.path.parent_path().filename().string();
      if (!perFolder.count(folder)) folderOrder.push_back(folder);
      Counts& c = perFolder[folder];
      for (const auto& t : mf.tests) {
        std::string id = folder + "/" + (t.name.empty() ? t.node.value : t.name);
        auto h = table.find(t.type);
        if (h == table.end()) {
          ++c.skip;
          ++total.skip;
          skips.push_back(id + " (" + shortType(t.type) + "): " + skipReason(t.type));
          continue;
        }
        Outcome o;
        try {
          o = h->second(t);
        } catch (const std::exception& e) {
          o = {Status::Fail, std::string("exception: ") + e.what()};
        }
        if (o.status == Status::Pass) {
          ++c.pass;
          ++total.pass;
        } else if (o.status == Status::Skip) {
          ++c.skip;
          ++total.skip;
          skips.push_back(id + " (" + shortType(t.type) + "): " + o.message);
        } else {
          ++c.fail;
          ++total.fail;
          std::string approval =
              t.approval.empty() ? "no approval" : t.approval.substr(t.approval.find('#') + 1);
          failures.push_back(id + " (" + shortType(t.type) + ", " + approval + "): " + o.message);
        }
      }
    }
  }

  std::printf("%-28s %6s %6s %6s\n", "folder", "pass", "fail", "skip");
  for (const auto& f : folderOrder) {
    const Counts& c = perFolder[f];
    if (c.pass + c.fail + c.skip == 0) continue;
    std::printf("%-28s %6d %6d %6d\n", f.c_str(), c.pass, c.fail, c.skip);
  }
  std::printf("%-28s %6d %6d %6d\n", "TOTAL", total.pass, total.fail, total.skip);
  if (listSkips && !skips.empty()) {
    std::printf("\nSkipped (%zu):\n", skips.size());
    for (const auto& s : skips) std::printf("  %s\n", s.c_str());
  }
  if (!failures.empty()) {
    std::printf("\nFailures (%zu):\n", failures.size());
    for (const auto& f : failures) std::printf("  %s\n", f.c_str());
  }
  return failures.empty() ? 0 : 1;
}
