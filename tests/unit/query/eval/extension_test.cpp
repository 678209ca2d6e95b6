// SPDX-License-Identifier: MIT
// Extension functions through the whole engine: parsed with their arity, evaluated on terms
// or on ids, unknown IRIs as expression errors.
#include "query/expr/extension.h"

#include "eval_fixture.h"

namespace rkg::query::testing {
namespace {

constexpr std::string_view kPrefix =
    "PREFIX : <http://ex/> PREFIX fn: <http://example.org/test-fn#> "
    "PREFIX xsd: <http://www.w3.org/2001/XMLSchema#> ";
std::string q(std::string_view body) { return std::string(kPrefix) + std::string(body); }

// Registered once for the process: fn:twice on values, fn:same on ids (it returns its
// argument's id, so it sees ids without decoding them).
void registerTestFunctions() {
  static const bool done = [] {
    auto& registry = expr::FunctionRegistry::global();
    expr::ExtensionFunction twice;
    twice.iri = "http://example.org/test-fn#twice";
    twice.onValues = [](std::span<const storage::TermView> args,
                        expr::FunctionContext&) -> std::optional<storage::Term> {
      if (args[0].kind != storage::TermKind::Literal) return std::nullopt;
      return storage::Term::literal(std::string(args[0].value) + std::string(args[0].value));
    };
    registry.add(std::move(twice));
    expr::ExtensionFunction same;
    same.iri = "http://example.org/test-fn#same";
    same.arity = {1, 2};
    same.onIds = [](std::span<const storage::TermId> args,
                    expr::IdScope& scope) -> std::optional<storage::TermId> {
      if (args.size() == 2 && scope.term(args[1]).value != "ok") return std::nullopt;
      return args[0];
    };
    registry.add(std::move(same));
    return true;
  }();
  (void)done;
}

class ExtensionTest : public EngineFixture {
 protected:
  void SetUp() override {
    registerTestFunctions();
    load(R"(@prefix : <http://ex/> .
      :a :name "ab" ; :n "7" .
      :b :name "c" ; :n "x" .)");
  }
};

TEST_F(ExtensionTest, CallsOnValuesAndOnIds) {
  expectRows(q("SELECT ?s ?t WHERE { ?s :name ?n BIND(fn:twice(?n) AS ?t) }"),
             "?s\t?t\n<http://ex/a>\t\"abab\"\n<http://ex/b>\t\"cc\"\n");
  expectRows(q("SELECT ?s WHERE { ?s :name ?n FILTER(fn:same(?n) = \"ab\") }"),
             "?s\n<http://ex/a>\n");
  expectRows(q("SELECT ?s ?m WHERE { ?s :name ?n BIND(fn:same(?n, \"no\") AS ?m) }"),
             "?s\t?m\n<http://ex/a>\t\n<http://ex/b>\t\n");
  expectRows(q("SELECT ?s ?m WHERE { ?s :name ?n BIND(fn:same(?n, \"ok\") AS ?m) }"),
             "?s\t?m\n<http://ex/a>\t\"ab\"\n<http://ex/b>\t\"c\"\n");
}

TEST_F(ExtensionTest, XsdCastsAreRegisteredFunctions) {
  expectRows(q("SELECT ?s ?i WHERE { ?s :n ?n BIND(xsd:integer(?n) AS ?i) }"),
             "?s\t?i\n<http://ex/a>\t7\n<http://ex/b>\t\n");
}

TEST_F(ExtensionTest, ArityIsCheckedWhenParsing) {
  EXPECT_THROW(run(q("SELECT * WHERE { BIND(fn:twice() AS ?x) }")), ParseError);
  EXPECT_THROW(run(q("SELECT * WHERE { BIND(fn:same(1, 2, 3) AS ?x) }")), ParseError);
  EXPECT_THROW(run(q("SELECT * WHERE { FILTER(xsd:integer(1, 2)) }")), ParseError);
  try {
    run(q("SELECT * WHERE { BIND(xsd:double() AS ?x) }"));
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("takes 1 argument, not 0"), std::string::npos) << e.what();
  }
}

TEST_F(ExtensionTest, UnknownFunctionIsAnExpressionError) {
  expectRows(q("SELECT ?s ?x WHERE { ?s :name ?n BIND(fn:nothing(?n) AS ?x) }"),
             "?s\t?x\n<http://ex/a>\t\n<http://ex/b>\t\n");
}

}  // namespace
}  // namespace rkg::query::testing
