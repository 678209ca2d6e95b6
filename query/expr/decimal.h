// SPDX-License-Identifier: MIT
// Exact xsd:decimal (and xsd:integer) arithmetic: value = mantissa * 10^-scale.
// Small values live in an int64 mantissa without any allocation; a result that does not fit
// moves to a GMP integer mantissa, and moves back once it fits again.
#pragma once

#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rkg::query::expr {

class Decimal {
 public:
  Decimal() = default;
  Decimal(std::int64_t v) : m_(v) {}  // NOLINT: implicit from integers on purpose
  /// mantissa * 10^-scale.
  static Decimal fromScaled(std::int64_t mantissa, std::uint32_t scale);
  Decimal(const Decimal& o) : m_(o.m_), scale_(o.scale_) {
    if (o.big_) big_ = cloneBig(o.big_);
  }
  Decimal(Decimal&& o) noexcept : m_(o.m_), scale_(o.scale_), big_(o.big_) { o.big_ = nullptr; }
  Decimal& operator=(const Decimal& o) {
    if (this != &o) {
      if (big_ || o.big_) assignBig(o);
      m_ = o.m_;
      scale_ = o.scale_;
    }
    return *this;
  }
  Decimal& operator=(Decimal&& o) noexcept {
    if (this != &o) {
      if (big_) freeBig(big_);
      m_ = o.m_;
      scale_ = o.scale_;
      big_ = o.big_;
      o.big_ = nullptr;
    }
    return *this;
  }
  ~Decimal() {
    if (big_) freeBig(big_);
  }

  /// XSD lexical forms: integer `[+-]?[0-9]+`; decimal `[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)`.
  /// No surrounding whitespace is accepted.
  static std::optional<Decimal> parseInteger(std::string_view s);
  static std::optional<Decimal> parseDecimal(std::string_view s);
  /// The decimal nearest a finite double, through its shortest round-trip digits
  /// (so 0.1 -> 0.1); nullopt for NaN and the infinities.
  static std::optional<Decimal> fromDouble(double d);
  /// Same through a float's shortest digits (1.1f -> 1.1).
  static std::optional<Decimal> fromFloat(float f);
  /// `[+-]?digits(.digits)?([eE][+-]?digits)?` read exactly (exponent within +-100000).
  static std::optional<Decimal> parseScientific(std::string_view s);

  int sign() const;
  bool isZero() const { return sign() == 0; }
  bool isIntegral() const { return scale_ == 0; }
  std::uint32_t scale() const { return scale_; }
  /// The value as an int64 when it is integral and fits.
  std::optional<std::int64_t> toInt64() const;
  double toDouble() const;
  float toFloat() const;

  Decimal operator-() const;
  friend Decimal operator+(const Decimal& a, const Decimal& b);
  friend Decimal operator-(const Decimal& a, const Decimal& b);
  friend Decimal operator*(const Decimal& a, const Decimal& b);
  /// a / b, exact when the quotient terminates within the precision, else rounded half to
  /// even at max(a.scale, b.scale) + kDivisionDigits fraction digits. nullopt when b == 0.
  static std::optional<Decimal> divide(const Decimal& a, const Decimal& b);
  /// Integer division truncating toward zero (op:numeric-integer-divide); nullopt when b == 0.
  static std::optional<Decimal> integerDivide(const Decimal& a, const Decimal& b);
  static constexpr std::uint32_t kDivisionDigits = 20;

  Decimal abs() const { return sign() < 0 ? -*this : *this; }
  Decimal floor() const;
  Decimal ceil() const;
  /// fn:round: half toward positive infinity.
  Decimal round() const;
  /// Toward zero.
  Decimal truncate() const;

  friend std::strong_ordering operator<=>(const Decimal& a, const Decimal& b);
  friend bool operator==(const Decimal& a, const Decimal& b) { return (a <=> b) == 0; }

  /// Canonical lexical forms. For an integral value `forcePoint` chooses between "3.0"
  /// (XSD 1.0 canonical decimal) and "3" (XSD 1.1 / integer form); otherwise the shortest
  /// exact digits ("1.5", "-0.25").
  void appendTo(std::string& out, bool forcePoint) const;
  std::string toString(bool forcePoint = false) const;

 private:
  struct Big;
  friend struct DecimalImpl;
  static Big* cloneBig(const Big* b);
  static void freeBig(Big* b) noexcept;
  void assignBig(const Decimal& o);
  void normalize();

  std::int64_t m_ = 0;        // mantissa when !big_
  std::uint32_t scale_ = 0;   // power of ten divisor; no trailing zeros when > 0
  Big* big_ = nullptr;        // owned mantissa when it does not fit an int64
};

}  // namespace rkg::query::expr
