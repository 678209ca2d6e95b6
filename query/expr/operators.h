// SPDX-License-Identifier: MIT
// SPARQL 1.1 operators (§17.3 operator mapping): comparisons, arithmetic with XPath numeric
// promotion, effective boolean value, three-valued logic, sameTerm and RDFterm-equal.
// Every function reports a SPARQL expression error as nullopt (or Tri::Error); none throws.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "query/expr/value.h"

namespace rkg::query::expr {

/// SPARQL's three-valued logic: an expression error is a third truth value.
enum class Tri : std::uint8_t { False = 0, True = 1, Error = 2 };

inline Tri toTri(std::optional<bool> b) { return b ? (*b ? Tri::True : Tri::False) : Tri::Error; }
inline Tri toTri(bool b) { return b ? Tri::True : Tri::False; }
/// `A || B`: true if either is true, else error if either is an error, else false.
inline Tri logicalOr(Tri a, Tri b) {
  if (a == Tri::True || b == Tri::True) return Tri::True;
  if (a == Tri::Error || b == Tri::Error) return Tri::Error;
  return Tri::False;
}
/// `A && B`: false if either is false, else error if either is an error, else true.
inline Tri logicalAnd(Tri a, Tri b) {
  if (a == Tri::False || b == Tri::False) return Tri::False;
  if (a == Tri::Error || b == Tri::Error) return Tri::Error;
  return Tri::True;
}
inline Tri logicalNot(Tri a) { return a == Tri::Error ? Tri::Error : a == Tri::True ? Tri::False : Tri::True; }

/// Effective boolean value (§17.2.2): booleans and numbers by value (an invalid lexical form
/// gives false), strings (simple, xsd:string, language-tagged) by non-emptiness; anything
/// else is an error.
std::optional<bool> effectiveBooleanValue(const Value& v);
std::optional<bool> effectiveBooleanValue(TermView t);

enum class CompareOp : std::uint8_t { Eq, Ne, Lt, Gt, Le, Ge };

/// The outcome of comparing two values.
enum class Order : std::uint8_t {
  Less,
  Equal,
  Greater,
  EqualNoOrder,   ///< identical IRIs, blank nodes, unknown-type literals, equal xsd:durations:
                  ///< = true, != false, the orderings errors
  Unordered,      ///< NaN involved: = is false, != true, the orderings false
  NotEqual,       ///< different value spaces (or IRIs, blank nodes): = false, != true, < error
  Indeterminate,  ///< XSD partial order undecided (time zones), or unknown literal: error
  TypeError,      ///< = and < both errors
};

/// Compares by value per the operator mapping: numerics with promotion, strings by code
/// point, booleans, dateTimes/dates/times with time zones, durations; same-language
/// strings; for other terms RDFterm-equal (identical terms are EqualNoOrder; two literals of which
/// one has an unknown datatype or is ill-typed give Indeterminate; known but different value
/// spaces give NotEqual).
Order compareValues(const Value& a, const Value& b);
/// The SPARQL operator result: nullopt is an expression error.
std::optional<bool> applyCompare(CompareOp op, Order o);
inline std::optional<bool> compare(CompareOp op, const Value& a, const Value& b) {
  return applyCompare(op, compareValues(a, b));
}
std::optional<bool> compare(CompareOp op, TermView a, TermView b);

/// RDFterm-equal (§17.4.1.7): true for the same term, error for two different literals,
/// false otherwise.
std::optional<bool> rdfTermEqual(TermView a, TermView b);
/// sameTerm: the same RDF term (language tags compared case-insensitively).
bool sameTerm(TermView a, TermView b);

enum class ArithOp : std::uint8_t { Add, Sub, Mul, Div };

/// Numeric arithmetic with XPath promotion (integer -> decimal -> float -> double; derived
/// integer types count as xsd:integer). integer / integer is a decimal; integer or decimal
/// division by zero is an error; float/double follow IEEE 754. Also dateTime - dateTime
/// (a dayTimeDuration), dateTime/date/time +- durations and duration +- duration (extensions
/// from XPath).
std::optional<Value> arithmetic(ArithOp op, const Value& a, const Value& b);
std::optional<Term> arithmetic(ArithOp op, TermView a, TermView b);
std::optional<Value> unaryMinus(const Value& a);
std::optional<Value> unaryPlus(const Value& a);
std::optional<Term> unaryMinus(TermView a);
std::optional<Term> unaryPlus(TermView a);

/// The helper for `lhs IN (list)`: true if some element is `=`, else error if some
/// comparison was an error, else false. NOT IN is logicalNot of it. A nullopt element is an
/// element whose expression raised an error.
Tri inList(TermView lhs, std::span<const std::optional<TermView>> list);
Tri inList(TermView lhs, std::span<const TermView> list);

}  // namespace rkg::query::expr
