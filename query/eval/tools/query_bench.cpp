// SPDX-License-Identifier: MIT
// In-process query latency tool: loads a file into a store (optional), then runs query files
// through the engine several times and prints the median latency and row count of each.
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
#include "storage/clock.h"

using namespace rkg;

namespace {

double threadCpuMs() { return storage::threadCpuSeconds() * 1e3; }

// JSON string escaping for the dump files.
void appendJson(std::string& out, std::string_view s) {
  out += '"';
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  out += '"';
}

void appendTerm(std::string& out, const std::optional<storage::TermView>& t) {
  if (!t) {
    out += "null";
    return;
  }
  out += t->isIri() ? "[\"uri\"," : t->isBlank() ? "[\"bnode\"," : "[\"literal\",";
  appendJson(out, t->value);
  out += ',';
  if (!t->lang.empty())
    appendJson(out, "@" + std::string(t->lang));
  else if (t->isLiteral())
    appendJson(out, t->datatype);
  else
    out += "null";
  out += ']';
}

/// Counts rows; optionally keeps them as the bench kit's dump JSON (for comparing answers).
class CountingSink final : public query::ResultSink {
 public:
  explicit CountingSink(bool keep) : keep_(keep) {}
  void begin(std::span<const std::string> vars) override {
    form_ = "SELECT";
    for (const auto& v : vars) vars_.push_back(v);
  }
  void row(std::span<const std::optional<storage::TermView>> values) override {
    ++rows;
    if (!keep_) return;
    rows_ += rows_.empty() ? "[" : ",[";
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i) rows_ += ',';
      appendTerm(rows_, values[i]);
    }
    rows_ += ']';
  }
  void end() override {}
  void boolean(bool value) override {
    answer = value;
    form_ = "ASK";
  }
  void triple(const storage::TermView& s, const storage::TermView& p,
              const storage::TermView& o) override {
    ++rows;
    form_ = "CONSTRUCT";
    vars_ = {"s", "p", "o"};
    if (!keep_) return;
    rows_ += rows_.empty() ? "[" : ",[";
    appendTerm(rows_, s);
    rows_ += ',';
    appendTerm(rows_, p);
    rows_ += ',';
    appendTerm(rows_, o);
    rows_ += ']';
  }
  std::string json() const {
    std::string out = "{\"form\":\"" + form_ + "\",\"vars\":[";
    for (std::size_t i = 0; i < vars_.size(); ++i) {
      if (i) out += ',';
      appendJson(out, vars_[i]);
    }
    out += "],\"rows\":[" + rows_ + "],\"boolean\":";
    out += answer ? (*answer ? "true" : "false") : "null";
    return out + "}";
  }
  std::uint64_t rows = 0;
  std::optional<bool> answer;

 private:
  bool keep_;
  std::string form_ = "SELECT", rows_;
  std::vector<std::string> vars_;
};

}  // namespace

int main(int argc, char** argv) {
  std::string db, loadFile, dumpDir;
  bool unionDefault = false, explain = false, markdown = false, txnPerRun = false, eachRun = false;
  int repeat = 15;
  long hotCacheMiB = -1;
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
    else if (a == "--markdown")
      markdown = true;
    else if (a == "--dump" && i + 1 < argc)
      dumpDir = argv[++i];
    else if (a == "--repeat" && i + 1 < argc)
      repeat = std::stoi(argv[++i]);
    else if (a == "--each-run")
      eachRun = true;  // print every run's stage times (first runs after another query)
    else if (a == "--txn-per-run")
      txnPerRun = true;  // a read transaction per run, as the server does (timed with it)
    else if (a == "--hot-cache-mib" && i + 1 < argc)
      hotCacheMiB = std::stol(argv[++i]);
    else
      files.push_back(a);
  }
  if (db.empty()) {
    std::cerr << "usage: rkg_query_bench --db PATH [--load FILE] [--union] [--repeat N] "
                 "[--explain] [--markdown] [--dump DIR] [--hot-cache-mib N] [--txn-per-run] "
                 "[--each-run] "
                 "QUERY.rq...\n";
    return 2;
  }
  storage::StoreOptions storeOptions;
  if (hotCacheMiB >= 0) storeOptions.hotCacheBytes = static_cast<std::size_t>(hotCacheMiB) << 20;
  storage::QuadStore store(db, storeOptions);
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
  double minLogSum = 0;
  // Plain columns, or a markdown table (--markdown) for reports.
  const char* rowFormat =
      markdown ? "| %s | %.3f | %.3f | %.3f | %llu%s |\n" : "%-40s %10.3f %10.3f %10.3f %10llu%s\n";
  if (markdown)
    std::printf(
        "| query | median ms | CPU ms (median) | CPU ms (min) | rows "
        "|\n|---|---:|---:|---:|---:|\n");
  else
    std::printf("%-40s %10s %10s %10s %10s\n", "query", "median ms", "cpu ms", "min cpu", "rows");
  for (const auto& f : files) {
    std::ifstream in(f);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    std::optional<storage::ReadTxn> shared;
    if (!txnPerRun) shared.emplace(store.read());
    if (explain) {
      auto snap = store.read();
      std::cout << engine.explain(snap, text, options) << "\n";
    }
    std::vector<double> times, cpu;
    std::uint64_t rows = 0;
    std::optional<bool> answer;
    for (int k = 0; k < repeat; ++k) {
      CountingSink sink(!dumpDir.empty() && k == repeat - 1);  // the warmed-up run
      auto t0 = std::chrono::steady_clock::now();
      double c0 = threadCpuMs();
      std::optional<storage::ReadTxn> own;
      if (!shared) own.emplace(store.read());
      auto st = engine.execute(shared ? *shared : *own, text, options, sink);
      own.reset();
      if ((k == repeat - 1 && explain) || eachRun)
        std::printf("  parse %.3f ms, optimize %.3f ms, plan %.3f ms, eval %.3f ms\n",
                    st.parseMicros / 1e3, st.optimizeMicros / 1e3, st.planMicros / 1e3,
                    st.evalMicros / 1e3);
      cpu.push_back(threadCpuMs() - c0);
      times.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      rows = sink.rows;
      answer = sink.answer;
      if (!dumpDir.empty() && k == repeat - 1) {
        std::string base = f.substr(f.find_last_of('/') + 1);
        base = base.substr(0, base.rfind('.'));
        std::ofstream(dumpDir + "/" + base + ".json") << sink.json();
      }
    }
    std::sort(times.begin(), times.end());
    std::sort(cpu.begin(), cpu.end());
    double med = times[times.size() / 2];
    double cpuMed = cpu[cpu.size() / 2];
    minLogSum += std::log(std::max(cpu.front(), 1e-3));
    logSum += std::log(std::max(med, 1e-3));
    cpuLogSum += std::log(std::max(cpuMed, 1e-3));
    ++n;
    std::string name = f.substr(f.find_last_of('/') + 1);
    std::printf(rowFormat, name.c_str(), med, cpuMed, cpu.front(),
                static_cast<unsigned long long>(rows),
                answer ? (*answer ? " (true)" : " (false)") : "");
  }
  if (n)
    std::printf(markdown ? "| %s | %.3f | %.3f | %.3f | |\n" : "%-40s %10.3f %10.3f %10.3f\n",
                "geometric mean", std::exp(logSum / n), std::exp(cpuLogSum / n),
                std::exp(minLogSum / n));
  const storage::HotCacheStats hot = store.hotCacheStats();
  std::fprintf(
      stderr, "hot-range cache: %llu arrays, %.1f MiB, %llu built, %llu refused\n",
      static_cast<unsigned long long>(hot.runs), static_cast<double>(hot.bytes) / (1 << 20),
      static_cast<unsigned long long>(hot.builds), static_cast<unsigned long long>(hot.refused));
  return 0;
}
