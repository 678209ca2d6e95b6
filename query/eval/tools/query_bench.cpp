// SPDX-License-Identifier: MIT
// In-process query latency tool: loads a file into a store (optional), then runs query files
// through the engine several times and prints the median latency and row count of each.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "query/engine.h"
#include "storage/bulk_loader.h"

using namespace rkg;

namespace {

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) / 1e6;
}

class CountingSink final : public query::ResultSink {
 public:
  void begin(std::span<const std::string>) override {}
  void row(std::span<const std::optional<storage::TermView>> values) override {
    ++rows;
    for (const auto& v : values)
      if (v) bytes += v->value.size();
  }
  void end() override {}
  void boolean(bool value) override { answer = value; }
  void triple(const storage::TermView& s, const storage::TermView&,
              const storage::TermView&) override {
    ++rows;
    bytes += s.value.size();
  }
  std::uint64_t rows = 0, bytes = 0;
  std::optional<bool> answer;
};

}  // namespace

int main(int argc, char** argv) {
  std::string db, loadFile;
  bool unionDefault = false, explain = false;
  int repeat = 15;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--db" && i + 1 < argc)
      db = argv[++i];
    else if (a == "--load" && i + 1 < argc)
      loadFile = argv[++i];
    else if (a == "--union")
      unionDefault = true;
    else if (a == "--explain")
      explain = true;
    else if (a == "--repeat" && i + 1 < argc)
      repeat = std::stoi(argv[++i]);
    else
      files.push_back(a);
  }
  if (db.empty()) {
    std::cerr << "usage: rkg_query_bench --db PATH [--load FILE] [--union] [--repeat N] "
                 "[--explain] QUERY.rq...\n";
    return 2;
  }
  storage::QuadStore store(db);
  if (!loadFile.empty()) {
    auto t0 = std::chrono::steady_clock::now();
    auto txn = store.write();
    storage::BulkLoader loader(txn);
    loader.load(loadFile, {});
    auto r = loader.finish();
    txn.commit();
    std::cerr << "loaded " << r.statements << " statements in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
              << " s\n";
  }
  query::QueryEngine engine;
  query::QueryOptions options;
  options.unionDefaultGraph = unionDefault;
  double logSum = 0;
  int n = 0;
  double cpuLogSum = 0;
  std::printf("%-40s %10s %10s %10s\n", "query", "median ms", "cpu ms", "rows");
  for (const auto& f : files) {
    std::ifstream in(f);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    auto snap = store.read();
    if (explain) std::cout << engine.explain(snap, text, options) << "\n";
    std::vector<double> times, cpu;
    std::uint64_t rows = 0;
    std::optional<bool> answer;
    for (int k = 0; k < repeat; ++k) {
      CountingSink sink;
      auto t0 = std::chrono::steady_clock::now();
      double c0 = threadCpuMs();
      engine.execute(snap, text, options, sink);
      cpu.push_back(threadCpuMs() - c0);
      times.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      rows = sink.rows;
      answer = sink.answer;
    }
    std::sort(times.begin(), times.end());
    std::sort(cpu.begin(), cpu.end());
    double med = times[times.size() / 2];
    double cpuMed = cpu[cpu.size() / 2];
    logSum += std::log(std::max(med, 1e-3));
    cpuLogSum += std::log(std::max(cpuMed, 1e-3));
    ++n;
    std::string name = f.substr(f.find_last_of('/') + 1);
    std::printf("%-40s %10.3f %10.3f %10llu%s\n", name.c_str(), med, cpuMed,
                static_cast<unsigned long long>(rows),
                answer ? (*answer ? " (true)" : " (false)") : "");
  }
  if (n)
    std::printf("%-40s %10.3f %10.3f\n", "geometric mean", std::exp(logSum / n),
                std::exp(cpuLogSum / n));
  return 0;
}
