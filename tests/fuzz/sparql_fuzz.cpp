// SPDX-License-Identifier: MIT
// SPARQL as a client sends it: the input is parsed, translated, optimized, planned and
// evaluated as a query on a small store built from inline Turtle, and as an update in a
// transaction that is rolled back (so no input changes what the next one does); its algebra is
// printed too. A short deadline and a row limit bound each run. Every outcome but a
// rkg::query::QueryError (bad syntax, a limit, the deadline, an evaluation or update error) is
// a finding: an uncaught exception aborts, as do crashes and sanitizer reports.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "query/algebra/algebra.h"
#include "query/engine.h"
#include "query/parse/parser.h"
#include "query/update/engine_evaluator.h"
#include "query/update/update.h"
#include "storage/bulk_loader.h"
#include "storage/quad_store.h"

using namespace rkg;

namespace {

constexpr std::string_view kData = R"(
@prefix : <http://ex/> .
@prefix xsd: <http://www.w3.org/2001/XMLSchema#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
:a :p :b ; :q 1 ; :name "alice"@en ; :t "2024-01-01T00:00:00Z"^^xsd:dateTime .
:b :p :c ; :q 2.5 ; :name "bob" ; :r _:x .
:c :p :a ; :q "3"^^xsd:integer ; :s true .
_:x :p :a ; :q 1e3 .
:Robot rdfs:subClassOf :Agent . :Agent rdfs:subClassOf :Thing .
:a a :Robot . :b a :Agent .
:list :items ( 1 2 3 ) .
)";

struct World {
  std::string path;
  std::unique_ptr<storage::QuadStore> store;
  query::QueryEngine engine;
  std::unique_ptr<query::update::PatternEvaluator> evaluator;
};

World& world() {
  static World* w = [] {
    auto* x = new World;
    x->path = (std::filesystem::temp_directory_path() /
               ("rkg-sparql-fuzz-" + std::to_string(getpid())))
                  .string();
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(x->path + suffix);
    x->store = std::make_unique<storage::QuadStore>(x->path);
    auto txn = x->store->write();
    storage::BulkLoader loader(txn);
    storage::LoadOptions lo;
    lo.syntax = storage::RdfSyntax::Turtle;
    lo.baseIri = "http://ex/";
    loader.loadString(kData, lo);
    lo.graph = storage::Term::iri("http://ex/g");
    loader.loadString(kData, lo);
    loader.finish();
    txn.commit();
    x->evaluator = query::update::makeEngineEvaluator();
    std::atexit([] {
      World& w = world();
      w.store.reset();
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(w.path + suffix);
    });
    return x;
  }();
  return *w;
}

std::chrono::steady_clock::time_point soon() {
  return std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  World& w = world();
  try {
    query::parse::Options po;
    po.deadline = soon();
    (void)query::algebra::toSse(query::algebra::translate(query::parse::parseQuery(text, po)));
  } catch (const query::QueryError&) {
  }
  try {
    query::QueryOptions options;
    options.deadline = soon();
    options.rowLimit = 1000;
    query::CollectingSink sink;
    auto snapshot = w.store->read();
    w.engine.execute(snapshot, text, options, sink);
  } catch (const query::QueryError&) {
  }
  try {
    query::parse::Options po;
    po.deadline = soon();
    auto update = query::parse::parseUpdate(text, po);
    (void)query::algebra::toSse(query::algebra::translate(update));
    query::update::UpdateOptions uo;
    uo.evaluator = w.evaluator.get();
    uo.blankPrefix = "f_";
    auto txn = w.store->write();
    query::update::execute(txn, update, uo);  // never committed: rolled back
  } catch (const query::QueryError&) {
  }
  return 0;
}
