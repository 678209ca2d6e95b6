// SPDX-License-Identifier: MIT
// Test fixture: a temporary store loaded from inline TriG, queried through the engine.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "query/engine.h"
#include "query/results/compare.h"
#include "query/results/reader.h"
#include "storage/bulk_loader.h"
#include "tests/unit/storage/test_util.h"

namespace rkg::query::testing {

class EngineFixture : public ::testing::Test {
 protected:
  void load(std::string_view trig) {
    store_ = std::make_unique<storage::QuadStore>(db_.path());
    auto txn = store_->write();
    storage::BulkLoader loader(txn);
    storage::LoadOptions lo;
    lo.syntax = storage::RdfSyntax::TriG;
    lo.baseIri = "http://ex/";
    loader.loadString(trig, lo);
    loader.finish();
    txn.commit();
  }

  CollectingSink run(std::string_view sparql, QueryOptions options = {}) {
    auto snap = store_->read();
    stats_ = snap.stats();
    options.statistics = &stats_;
    CollectingSink sink;
    engine_.execute(snap, sparql, options, sink);
    return sink;
  }

  std::string explain(std::string_view sparql, QueryOptions options = {}) {
    auto snap = store_->read();
    stats_ = snap.stats();
    options.statistics = &stats_;
    return engine_.explain(snap, sparql, options);
  }

  /// Runs `sparql` and compares with `expectedTsv` (a SPARQL TSV document) as a bag, or as a
  /// sequence when `ordered`.
  void expectRows(std::string_view sparql, std::string_view expectedTsv, bool ordered = false,
                  QueryOptions options = {}) {
    CollectingSink sink = run(sparql, options);
    results::QueryResult expected = results::readTsvResults(expectedTsv);
    std::string why;
    EXPECT_TRUE(results::equivalent(expected, sink.result(),
                                    results::CompareOptions{ordered, false, false, 1000000}, &why))
        << why << "\nactual:\n"
        << results::serialize(sink.result(), results::Format::Tsv);
  }

  bool ask(std::string_view sparql, QueryOptions options = {}) {
    CollectingSink sink = run(sparql, options);
    EXPECT_TRUE(sink.result().boolean.has_value());
    return sink.result().boolean.value_or(false);
  }

  storage::testing::TempDb db_;
  std::unique_ptr<storage::QuadStore> store_;
  storage::StoreStats stats_;
  QueryEngine engine_;
};

}  // namespace rkg::query::testing
