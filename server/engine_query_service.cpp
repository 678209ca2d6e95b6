// SPDX-License-Identifier: MIT
// QueryService over the query engine: the form from the parser, the answer from QueryEngine.
#include "query/engine.h"
#include "query/parse/parser.h"
#include "server/query_service.h"

namespace rkg::server {
namespace {

class EnginePreparedQuery final : public PreparedQuery {
 public:
  EnginePreparedQuery(const query::QueryEngine& engine, const QueryRequest& request,
                      AnswerKind kind, unsigned maxDepth)
      : engine_(engine), text_(request.text), kind_(kind) {
    options_.maxDepth = maxDepth;
    options_.baseIri = request.baseIri;
    options_.unionDefaultGraph = request.unionDefaultGraph;
    options_.defaultGraphUris = request.defaultGraphs;
    options_.namedGraphUris = request.namedGraphs;
  }
  AnswerKind kind() const override { return kind_; }

  void run(const storage::Snapshot& snapshot, const QueryLimits& limits,
           query::results::ResultsWriter* rows, const TripleSink* triples) override {
    query::QueryOptions o = options_;
    o.deadline = limits.deadline;
    o.rowLimit = limits.maxRows;
    o.cancel = limits.cancel;
    o.services = limits.services;
    query::results::TableBuilder unused;
    query::WriterSink sink(rows ? *rows : unused, triples ? *triples : TripleSink{});
    engine_.execute(snapshot, text_, o, sink);
  }

  std::string explain(const storage::Snapshot& snapshot) override {
    return engine_.explain(snapshot, text_, options_);
  }

 private:
  const query::QueryEngine& engine_;
  std::string text_;
  AnswerKind kind_;
  query::QueryOptions options_;
};

class EngineQueryService final : public QueryService {
 public:
  explicit EngineQueryService(unsigned maxDepth) : maxDepth_(maxDepth) {}
  std::unique_ptr<PreparedQuery> prepare(const QueryRequest& request) override {
    query::parse::Options po;
    po.baseIri = request.baseIri;
    po.maxDepth = maxDepth_;
    auto form = query::parse::parseQuery(request.text, po).form;
    AnswerKind kind = form == query::ast::QueryForm::Select ? AnswerKind::Solutions
                      : form == query::ast::QueryForm::Ask  ? AnswerKind::Boolean
                                                            : AnswerKind::Graph;
    return std::make_unique<EnginePreparedQuery>(engine_, request, kind, maxDepth_);
  }
  std::unique_ptr<PreparedQuery> prepareKnown(const QueryRequest& request,
                                              AnswerKind kind) override {
    return std::make_unique<EnginePreparedQuery>(engine_, request, kind, maxDepth_);
  }

 private:
  query::QueryEngine engine_;
  unsigned maxDepth_;
};

}  // namespace

std::unique_ptr<QueryService> makeEngineQueryService(unsigned maxDepth) {
  return std::make_unique<EngineQueryService>(maxDepth);
}

}  // namespace rkg::server
