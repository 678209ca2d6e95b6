// SPDX-License-Identifier: MIT
// Functions named by an IRI (SPARQL §17.6): the one registry the parser (argument counts) and
// the evaluator (calls) read. The XSD constructor casts are registered here.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <shared_mutex>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>

#include "query/expr/functions.h"
#include "storage/quad_store.h"

namespace rkg::query::expr {

/// What a function evaluated on term ids may use: the snapshot the query reads, the term of
/// any id (also of terms the query computed), ids for terms it returns, and the per-query
/// function state. The evaluator's execution context implements it.
class IdScope {
 public:
  virtual ~IdScope() = default;
  virtual const storage::Snapshot& snapshot() const = 0;
  virtual const storage::Term& term(storage::TermId id) = 0;
  /// The id of `t`: the store's when it has the term, else one local to the query.
  virtual storage::TermId intern(const storage::Term& t) = 0;
  virtual FunctionContext& functions() = 0;
};

/// A function with an IRI name. At least one of `onValues` and `onIds` is set; the evaluator
/// calls `onIds` when it is set (arguments as ids, no decoding), else `onValues` on the
/// evaluated argument terms. Either returns nullopt for a SPARQL expression error.
struct ExtensionFunction {
  std::string iri;
  Arity arity{1, 1};
  /// Same arguments, same answer, no side effects: the optimizer may evaluate the call once
  /// when its arguments are constants.
  bool deterministic = true;
  std::function<std::optional<storage::Term>(std::span<const storage::TermView> args,
                                             FunctionContext& ctx)>
      onValues;
  std::function<std::optional<storage::TermId>(std::span<const storage::TermId> args,
                                               IdScope& scope)>
      onIds;
};

/// The functions known by IRI, for the whole process. Register at start-up (before queries
/// run, e.g. from main() or a module's initialization); lookups are thread-safe.
class FunctionRegistry {
 public:
  /// The process-wide registry, holding the XSD casts (xsd:string, xsd:boolean, xsd:integer,
  /// xsd:decimal, xsd:float, xsd:double, xsd:dateTime, xsd:date, xsd:time).
  static FunctionRegistry& global();

  FunctionRegistry() = default;
  FunctionRegistry(const FunctionRegistry&) = delete;
  FunctionRegistry& operator=(const FunctionRegistry&) = delete;

  /// Adds `f`; throws std::invalid_argument when its IRI is already registered, it has no
  /// evaluation, or its arity is empty.
  void add(ExtensionFunction f);
  /// The function called `iri`, or nullptr. The pointer stays valid for the registry's life.
  const ExtensionFunction* find(std::string_view iri) const;

 private:
  mutable std::shared_mutex mutex_;
  std::unordered_map<std::string, std::unique_ptr<const ExtensionFunction>> functions_;
};

/// `f` applied to `args`: nullopt (an expression error) for a count outside its arity.
std::optional<storage::Term> callExtension(const ExtensionFunction& f,
                                           std::span<const storage::TermView> args,
                                           FunctionContext& ctx);

}  // namespace rkg::query::expr
