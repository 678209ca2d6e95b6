// SPDX-License-Identifier: MIT
// How long WordNet's nouns take to convert and load into a fresh store (issue 18 point 1), and
// what a canonicalization through them costs: `rkg_wordnet_bench [--dir /usr/share/wordnet]`.
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <string>

#include <unistd.h>

#include "executor/specify/hook.h"
#include "executor/specify/specifier.h"
#include "executor/specify/wordnet.h"

namespace {

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace rkg::executor::specify;
  std::string dir = defaultWordNetDir();
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--dir") dir = argv[++i];
  const auto tmp =
      std::filesystem::temp_directory_path() / ("rkg_wordnet_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(tmp);
  {
    rkg::storage::QuadStore store((tmp / "wn.db").string());
    const double cpu0 = cpuSeconds();
    const auto t0 = std::chrono::steady_clock::now();
    const WordNetStats s = loadWordNet(store, dir, "https://w3id.org/rkg/graph/wordnet");
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "WordNet nouns: %zu synsets, %zu lemmas, %zu hypernym and %zu hyponym links, %zu "
        "polysemous lemmas\n%zu quads: convert %.0f ms, load and commit %.0f ms; wall %.2f s, "
        "CPU %.2f s (%.0f quads/s of CPU)\n",
        s.synsets, s.lemmas, s.hypernyms, s.hyponyms, s.polysemous, s.quads, s.parseMs, s.loadMs,
        wall, cpuSeconds() - cpu0, static_cast<double>(s.quads) / (cpuSeconds() - cpu0));

    ensureKnowledgeBase(store, RKG_SPECIFY_KB_DIR);
    const Specifier specifier;
    for (const char* context : {"grasp the tangerine", "grasp the screwdriver",
                                "move the thermos to the crate", "grasp the apple"}) {
      SpecifyRequest r;
      r.context = context;
      r.method = Method::Canonical;
      const auto snap = store.read();
      const auto t1 = std::chrono::steady_clock::now();
      const Specification spec = specifier.specify(snap, r);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
      std::printf("%-32s %-20s %7.1f ms  %s\n", context, spec.signature.c_str(), ms,
                  spec.concepts.empty() ? "" : spec.concepts.front().route.c_str());
    }
  }
  std::filesystem::remove_all(tmp);
  return 0;
}
