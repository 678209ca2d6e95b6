// SPDX-License-Identifier: MIT
// The registry of IRI-named functions: the XSD casts in it, adding, refusing, calling.
#include "query/expr/extension.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "test_util.h"

namespace rkg::query::expr {
namespace {
using namespace test;

TEST(FunctionRegistry, HoldsTheXsdCasts) {
  const auto& registry = FunctionRegistry::global();
  for (std::string_view type :
       {"string", "boolean", "integer", "decimal", "float", "double", "dateTime", "date", "time"}) {
    const ExtensionFunction* f = registry.find(std::string(v::kXsd) + std::string(type));
    ASSERT_NE(f, nullptr) << type;
    EXPECT_EQ(f->arity.min, 1);
    EXPECT_EQ(f->arity.max, 1);
    EXPECT_TRUE(f->deterministic);
  }
  EXPECT_EQ(registry.find(std::string(v::kXsd) + "int"), nullptr);
  EXPECT_EQ(registry.find("http://example.org/nothing"), nullptr);

  FunctionContext ctx;
  const ExtensionFunction& toInteger = *registry.find(v::kXsdInteger);
  Term arg = str("42");
  TermView args[] = {arg.view()};
  EXPECT_EQ(show(callExtension(toInteger, args, ctx)), "42^^integer");
  Term bad = str("4x2");
  TermView badArgs[] = {bad.view()};
  EXPECT_EQ(show(callExtension(toInteger, badArgs, ctx)), "ERROR");
  // A call with the wrong number of arguments is an expression error, not a crash.
  EXPECT_EQ(show(callExtension(toInteger, {}, ctx)), "ERROR");
  TermView two[] = {arg.view(), arg.view()};
  EXPECT_EQ(show(callExtension(toInteger, two, ctx)), "ERROR");
}

TEST(FunctionRegistry, AddsAndRefuses) {
  FunctionRegistry registry;
  ExtensionFunction f;
  f.iri = "http://example.org/fn#concat2";
  f.arity = {2, kVariadic};
  f.onValues = [](std::span<const TermView> args, FunctionContext&) -> std::optional<Term> {
    std::string s;
    for (const auto& a : args) s += a.value;
    return Term::literal(s);
  };
  registry.add(f);
  const ExtensionFunction* found = registry.find("http://example.org/fn#concat2");
  ASSERT_NE(found, nullptr);
  FunctionContext ctx;
  Term a = str("a"), b = str("b"), c = str("c");
  TermView args[] = {a.view(), b.view(), c.view()};
  EXPECT_EQ(show(callExtension(*found, args, ctx)), "\"abc\"");
  TermView one[] = {a.view()};
  EXPECT_EQ(show(callExtension(*found, one, ctx)), "ERROR");

  EXPECT_THROW(registry.add(f), std::invalid_argument);  // the IRI is taken
  ExtensionFunction none;
  none.iri = "http://example.org/fn#none";
  EXPECT_THROW(registry.add(none), std::invalid_argument);  // no evaluation
  ExtensionFunction empty = f;
  empty.iri = "http://example.org/fn#empty";
  empty.arity = {3, 2};
  EXPECT_THROW(registry.add(empty), std::invalid_argument);
  // A registry of its own: the process-wide one is untouched.
  EXPECT_EQ(FunctionRegistry::global().find("http://example.org/fn#concat2"), nullptr);
}

}  // namespace
}  // namespace rkg::query::expr
