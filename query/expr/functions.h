// SPDX-License-Identifier: MIT
// SPARQL 1.1 built-in functions (§17.4) and the XSD constructor casts (§17.5), called on
// already evaluated argument terms. A nullopt result is a SPARQL expression error.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>

#include "query/expr/regex.h"
#include "query/expr/value.h"

namespace rkg::query::expr {

enum class Builtin : std::uint8_t {
  // Special forms: the evaluator evaluates these itself (they see unevaluated arguments or
  // errors); callBuiltin returns nullopt for them.
  Bound,
  If,
  Coalesce,
  Exists,
  NotExists,
  // Functions on RDF terms
  Str,
  Lang,
  LangMatches,
  Datatype,
  Iri,
  Uri,
  BNode,
  Rand,
  Abs,
  Ceil,
  Floor,
  Round,
  Concat,
  Strlen,
  Ucase,
  Lcase,
  EncodeForUri,
  Contains,
  StrStarts,
  StrEnds,
  StrBefore,
  StrAfter,
  Year,
  Month,
  Day,
  Hours,
  Minutes,
  Seconds,
  Timezone,
  Tz,
  Now,
  Uuid,
  StrUuid,
  Md5,
  Sha1,
  Sha256,
  Sha384,
  Sha512,
  StrLang,
  StrDt,
  SameTerm,
  IsIri,
  IsUri,
  IsBlank,
  IsLiteral,
  IsNumeric,
  Regex,
  Substr,
  Replace,
};

struct Arity {
  std::uint8_t min;
  std::uint8_t max;  ///< kVariadic: no upper bound (CONCAT, COALESCE)
};
inline constexpr std::uint8_t kVariadic = 255;

/// One SPARQL built-in (§17.4). `builtins()` is the only table of their names and argument
/// counts: the parser reads it to parse calls, the planner and evaluator to dispatch them.
struct BuiltinSpec {
  Builtin id;
  std::string_view keyword;   ///< upper case, as the AST carries it ("ISIRI", "NOT EXISTS")
  std::string_view spelling;  ///< as the grammar spells it ("isIRI", "sameTerm")
  Arity arity;
  bool specialForm;    ///< BOUND, IF, COALESCE, EXISTS, NOT EXISTS: evaluated by the evaluator
  bool deterministic;  ///< false for RAND, NOW, UUID, STRUUID, BNODE: never constant-folded
};
std::span<const BuiltinSpec> builtins();
/// The built-in called `keyword` in any letter case ("strlen", "isIRI"), or nullptr.
const BuiltinSpec* findBuiltin(std::string_view keyword);
const BuiltinSpec& builtinSpec(Builtin b);

/// The built-in for an upper-case keyword ("STRLEN", "ISIRI", "SAMETERM", "NOT EXISTS").
inline std::optional<Builtin> lookupBuiltin(std::string_view upperCaseName) {
  const BuiltinSpec* s = findBuiltin(upperCaseName);
  return s && s->keyword == upperCaseName ? std::optional(s->id) : std::nullopt;
}
/// The keyword as the grammar spells it ("STRLEN", "isIRI", "sameTerm").
inline std::string_view builtinName(Builtin b) { return builtinSpec(b).spelling; }
inline Arity builtinArity(Builtin b) { return builtinSpec(b).arity; }
inline bool isSpecialForm(Builtin b) { return builtinSpec(b).specialForm; }
inline bool isNonDeterministic(Builtin b) { return !builtinSpec(b).deterministic; }

/// Per-query state the functions need: base IRI, NOW, random numbers, blank-node scoping
/// for BNODE(label), and the compiled-regex cache. One per query (not thread-safe).
class FunctionContext {
 public:
  /// `seed` 0 draws one from std::random_device.
  explicit FunctionContext(std::string baseIri = {}, std::uint64_t seed = 0);

  /// The base IRI for IRI()/URI() of a relative reference.
  std::string baseIri;
  /// Fixes NOW(); by default it is the time the context was made.
  void setNow(std::chrono::system_clock::time_point t) {
    nowTime_ = t;
    now_.reset();
  }
  const Term& now() const;
  /// Prefix of generated blank-node labels (default "g" + random hex + "n").
  void setBlankPrefix(std::string prefix) { blankPrefix_ = std::move(prefix); }
  /// Starts a new solution: BNODE("x") gives a new node again.
  void beginSolution() { bnodeScope_.clear(); }

  Term freshBlank();
  Term blankFor(std::string_view label);
  double random();
  std::string randomUuid();
  RegexCache& regexes() { return regexes_; }

 private:
  // Made on first use: most queries never call NOW(), RAND() or BNODE(), and seeding the
  // generator and formatting the time cost more than a small query's evaluation.
  std::mt19937_64& rng();
  const std::string& blankPrefix();
  std::chrono::system_clock::time_point nowTime_;
  mutable std::optional<Term> now_;
  std::uint64_t seed_;
  std::optional<std::mt19937_64> rng_;
  std::string blankPrefix_;
  std::uint64_t blankCounter_ = 0;
  std::unordered_map<std::string, std::string> bnodeScope_;
  RegexCache regexes_;
};

/// Calls a (non-special-form) built-in. Argument count is checked against builtinArity.
std::optional<Term> callBuiltin(Builtin b, std::span<const TermView> args, FunctionContext& ctx);
inline std::optional<Term> callBuiltin(Builtin b, std::initializer_list<TermView> args,
                                       FunctionContext& ctx) {
  return callBuiltin(b, std::span<const TermView>(args.begin(), args.size()), ctx);
}

/// A few built-ins with direct entry points for hot paths.
std::optional<bool> regexMatch(TermView text, TermView pattern, const TermView* flags,
                               FunctionContext& ctx);
std::optional<bool> langMatches(TermView tag, TermView range);
/// Argument compatibility of §17.4.3.1 (both simple/xsd:string, both same-language
/// strings, or a language-tagged string and a simple/xsd:string one).
bool argCompatible(TermView a, TermView b);

/// XSD constructor functions (casts), named by datatype IRI.
enum class CastTarget : std::uint8_t {
  String,
  Boolean,
  Integer,
  Decimal,
  Float,
  Double,
  DateTime,
  Date,
  Time
};
std::optional<CastTarget> lookupCast(std::string_view datatypeIri);
std::optional<Term> castTo(CastTarget target, TermView arg);

}  // namespace rkg::query::expr
