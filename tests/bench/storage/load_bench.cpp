// SPDX-License-Identifier: MIT
// rkg_storage_load_bench: what `rkg load` does to a new store (storage only): an unjournaled
// file, one BulkLoader transaction, makeDurable(); prints quads, seconds, quads/s, thread-summed
// CPU seconds, peak RSS and bytes per quad of the file.
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "storage/bulk_loader.h"
#include "storage/quad_store.h"

using namespace rkg::storage;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: rkg_storage_load_bench OUT.db FILE.nq...\n");
    return 2;
  }
  const std::string db = argv[1];
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::filesystem::remove(db + suffix);
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t added = 0;
  {
    StoreOptions so;
    so.unjournaled = true;
    QuadStore store(db, so);
    for (int i = 2; i < argc; ++i) {
      WriteTxn txn = store.write();
      BulkLoader loader(txn);
      loader.load(argv[i], {});
      added += loader.finish().added;
      txn.commit();
    }
    store.makeDurable();
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double cpu = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                     static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e6;
  const auto bytes = std::filesystem::file_size(db);
  std::printf(
      "%llu quads in %.1f s: %.0f quads/s, CPU %.1f s (%.0f quads/CPU-s), peak RSS %ld MiB, "
      "%.1f bytes/quad\n",
      static_cast<unsigned long long>(added), s, static_cast<double>(added) / s, cpu,
      static_cast<double>(added) / cpu, ru.ru_maxrss / 1024,
      static_cast<double>(bytes) / static_cast<double>(added));
  return 0;
}
