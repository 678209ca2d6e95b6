// SPDX-License-Identifier: MIT
// The value layer: an RDF term read as a typed XSD value (numbers, booleans, strings,
// dates and times, durations), and computed values written back as canonical literals.
// Reading a term allocates nothing for the common types; a Value borrows the term's strings.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "query/expr/datetime.h"
#include "query/expr/decimal.h"
#include "storage/term.h"

namespace rkg::query::expr {

using storage::Term;
using storage::TermKind;
using storage::TermView;

/// The datatypes the library knows. `Other` is any other datatype IRI.
enum class XsdType : std::uint8_t {
  String,
  LangString,
  Boolean,
  Decimal,
  Integer,
  NonPositiveInteger,
  NegativeInteger,
  Long,
  Int,
  Short,
  Byte,
  NonNegativeInteger,
  UnsignedLong,
  UnsignedInt,
  UnsignedShort,
  UnsignedByte,
  PositiveInteger,
  Float,
  Double,
  DateTime,
  DateTimeStamp,
  Date,
  Time,
  Duration,
  DayTimeDuration,
  YearMonthDuration,
  Other,
};

/// Recognises a datatype IRI (a few comparisons, no allocation).
XsdType xsdTypeOf(std::string_view datatypeIri);
/// The IRI of a known datatype (empty for Other).
std::string_view xsdTypeIri(XsdType t);
bool isIntegerType(XsdType t);
bool isNumericType(XsdType t);

namespace vocab {
using namespace storage::vocab;  // NOLINT: this namespace extends the storage vocabulary
inline constexpr std::string_view kXsdFloat = "http://www.w3.org/2001/XMLSchema#float";
inline constexpr std::string_view kXsdDate = "http://www.w3.org/2001/XMLSchema#date";
inline constexpr std::string_view kXsdTime = "http://www.w3.org/2001/XMLSchema#time";
inline constexpr std::string_view kXsdDuration = "http://www.w3.org/2001/XMLSchema#duration";
inline constexpr std::string_view kXsdDayTimeDuration =
    "http://www.w3.org/2001/XMLSchema#dayTimeDuration";
inline constexpr std::string_view kXsdYearMonthDuration =
    "http://www.w3.org/2001/XMLSchema#yearMonthDuration";
}  // namespace vocab

/// The numeric tower of XPath's type promotion: integer -> decimal -> float -> double.
enum class NumType : std::uint8_t { Integer = 0, Decimal = 1, Float = 2, Double = 3 };

enum class ValueKind : std::uint8_t {
  Iri,
  Blank,
  Numeric,
  Boolean,
  String,      ///< simple literal or xsd:string
  LangString,  ///< rdf:langString
  Temporal,    ///< xsd:dateTime, xsd:date, xsd:time
  Duration,    ///< xsd:duration and its two subtypes
  Other,       ///< literal of an unknown datatype
  IllTyped,    ///< literal of a known datatype whose lexical form is not valid for it
};

struct Value {
  ValueKind kind = ValueKind::IllTyped;
  XsdType type = XsdType::Other;  ///< the literal's datatype (literals only)
  NumType num = NumType::Integer;  ///< for Numeric
  bool boolean = false;            ///< for Boolean
  double dbl = 0;                  ///< Float and Double
  Decimal dec;                     ///< Integer and Decimal
  DateTime dt;                     ///< Temporal
  Duration dur;                    ///< Duration
  /// The term read (strings are borrowed). Computed values have an empty view.
  TermView term;

  bool isNumeric() const { return kind == ValueKind::Numeric; }
  bool isStringLike() const { return kind == ValueKind::String || kind == ValueKind::LangString; }
  std::string_view lexical() const { return term.value; }
  std::string_view lang() const { return term.lang; }

  static Value integer(Decimal v);
  static Value decimal(Decimal v);
  static Value ofDouble(double v);
  static Value ofFloat(float v);
  static Value ofBool(bool b);
  static Value ofDateTime(const DateTime& v);
  static Value ofDuration(const expr::Duration& d);
  /// The numeric value as a double (for Float/Double, or promoted).
  double asDouble() const;
};

/// Reads a term. Never fails: invalid literals come back as IllTyped.
Value readValue(TermView t);
inline Value readValue(const Term& t) { return readValue(t.view()); }

/// The canonical lexical form of a computed value of a known type:
/// integer "3"; decimal "3.0", "1.5" (XSD 1.0 canonical, always a point); double and float
/// "1.0E2", "-1.25E-3", "0.0E0", "INF", "-INF", "NaN"; boolean "true"/"false"; dateTime with
/// "Z" for UTC; durations such as "-PT8H", "P1Y2M", "PT0S".
void appendCanonical(std::string& out, const Value& v);
/// A literal term for a computed value (numeric, boolean, temporal, duration) in canonical
/// form with its base datatype (derived integer types become xsd:integer). For a value read
/// from a term, that term unchanged.
Term toTerm(const Value& v);

/// Numeric literal builders.
Term integerTerm(std::int64_t v);
Term integerTerm(const Decimal& v);
/// `forcePoint` false writes integral decimals as "3" (used for the rounding functions).
Term decimalTerm(const Decimal& v, bool forcePoint = true);
Term doubleTerm(double v);
Term floatTerm(float v);
Term booleanTerm(bool b);
Term stringTerm(std::string_view s);

/// The XSD canonical forms of doubles and floats ("1.0E2").
void appendCanonicalDouble(std::string& out, double v);
void appendCanonicalFloat(std::string& out, float v);

/// XPath's cast-to-string of a value (fn:string semantics): decimals and integral values
/// without ".0" ("1"), doubles between 1e-6 and 1e6 in plain decimal notation ("0.5",
/// "100"), others in scientific canonical form, booleans as "true"/"false", dates canonical.
/// nullopt for IRIs, blank nodes and ill-typed literals; strings and unknown datatypes give
/// their lexical form.
std::optional<std::string> castToStringLexical(const Value& v);

/// Lexical parsers for the numeric and boolean lexical spaces (strict, no whitespace).
std::optional<double> parseXsdDouble(std::string_view s);
std::optional<float> parseXsdFloat(std::string_view s);
std::optional<bool> parseXsdBoolean(std::string_view s);

}  // namespace rkg::query::expr
