// SPDX-License-Identifier: MIT
// Exact decimal arithmetic: int64 fast paths with overflow checks, GMP beyond them.
#include "query/expr/decimal.h"

#include <gmp.h>

#include <charconv>
#include <cmath>
#include <cstring>

namespace rkg::query::expr {

__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

struct Decimal::Big {
  mpz_t v;
  Big() { mpz_init(v); }
  Big(const Big& o) { mpz_init_set(v, o.v); }
  Big& operator=(const Big&) = delete;
  ~Big() { mpz_clear(v); }
};

namespace {

constexpr std::int64_t kPow10[19] = {1LL,
                                     10LL,
                                     100LL,
                                     1000LL,
                                     10000LL,
                                     100000LL,
                                     1000000LL,
                                     10000000LL,
                                     100000000LL,
                                     1000000000LL,
                                     10000000000LL,
                                     100000000000LL,
                                     1000000000000LL,
                                     10000000000000LL,
                                     100000000000000LL,
                                     1000000000000000LL,
                                     10000000000000000LL,
                                     100000000000000000LL,
                                     1000000000000000000LL};

struct Pow10Table {
  i128 v[39];
  constexpr Pow10Table() : v() {
    v[0] = 1;
    for (int i = 1; i < 39; ++i) v[i] = v[i - 1] * 10;
  }
};
constexpr Pow10Table kPow10Wide;
inline i128 pow10i128(unsigned e) { return kPow10Wide.v[e]; }  // e <= 38

/// RAII mpz for temporaries.
struct Z {
  mpz_t v;
  Z() { mpz_init(v); }
  explicit Z(std::int64_t x) {
    mpz_init(v);
    set64(x);
  }
  Z(const Z&) = delete;
  Z& operator=(const Z&) = delete;
  ~Z() { mpz_clear(v); }
  void set64(std::int64_t x) {
    // mpz_set_si takes a long, which is 64 bits on the supported (LP64) targets.
    static_assert(sizeof(long) == 8, "LP64 expected");
    mpz_set_si(v, static_cast<long>(x));
  }
  void set128(i128 x) {
    bool neg = x < 0;
    u128 u = neg ? -static_cast<u128>(x) : static_cast<u128>(x);
    mpz_set_ui(v, static_cast<unsigned long>(u >> 64));
    mpz_mul_2exp(v, v, 64);
    mpz_add_ui(v, v, static_cast<unsigned long>(u & 0xFFFFFFFFFFFFFFFFULL));
    if (neg) mpz_neg(v, v);
  }
};

void mulPow10(mpz_t r, unsigned e) {
  if (e == 0) return;
  Z p;
  mpz_ui_pow_ui(p.v, 10, e);
  mpz_mul(r, r, p.v);
}

}  // namespace

struct DecimalImpl {
  static void mant(const Decimal& d, mpz_t out) {
    if (d.big_) mpz_set(out, d.big_->v);
    else mpz_set_si(out, static_cast<long>(d.m_));
  }
  static Decimal fromMpz(const mpz_t v, std::uint32_t scale) {
    Decimal r;
    r.scale_ = scale;
    if (mpz_fits_slong_p(v)) {
      r.m_ = mpz_get_si(v);
    } else {
      r.big_ = new Decimal::Big();
      mpz_set(r.big_->v, v);
    }
    r.normalize();
    return r;
  }
  static Decimal fromI128(i128 v, std::uint32_t scale) {
    while (scale > 0 && v != 0 && v % 10 == 0) {
      v /= 10;
      --scale;
    }
    if (v >= INT64_MIN && v <= INT64_MAX) return Decimal::fromScaled(static_cast<std::int64_t>(v), scale);
    Z z;
    z.set128(v);
    return fromMpz(z.v, scale);
  }
  /// Both mantissas brought to the common scale max(a.scale, b.scale).
  static std::uint32_t aligned(const Decimal& a, const Decimal& b, mpz_t A, mpz_t B) {
    std::uint32_t s = std::max(a.scale_, b.scale_);
    mant(a, A);
    mant(b, B);
    mulPow10(A, s - a.scale_);
    mulPow10(B, s - b.scale_);
    return s;
  }
  /// Small mantissa brought to a larger scale, if it fits an int64.
  static bool scaleUp(std::int64_t m, std::uint32_t by, std::int64_t& out) {
    if (by > 18) return m == 0 ? (out = 0, true) : false;
    return !__builtin_mul_overflow(m, kPow10[by], &out);
  }
  enum class Mode { Floor, Ceil, Round, Trunc };
  static Decimal toIntegral(const Decimal& d, Mode mode) {
    if (d.scale_ == 0) return d;
    if (!d.big_ && d.scale_ <= 18) {
      std::int64_t p = kPow10[d.scale_];
      std::int64_t q = d.m_ / p, r = d.m_ % p;
      switch (mode) {
        case Mode::Floor: if (r < 0) --q; break;
        case Mode::Ceil: if (r > 0) ++q; break;
        case Mode::Trunc: break;
        case Mode::Round:
          // floor(x + 1/2)
          if (r > 0 && static_cast<i128>(r) * 2 >= p) ++q;
          else if (r < 0 && static_cast<i128>(-r) * 2 > p) --q;
          break;
      }
      return Decimal(q);
    }
    Z m, p, q;
    mant(d, m.v);
    mpz_ui_pow_ui(p.v, 10, d.scale_);
    switch (mode) {
      case Mode::Floor: mpz_fdiv_q(q.v, m.v, p.v); break;
      case Mode::Ceil: mpz_cdiv_q(q.v, m.v, p.v); break;
      case Mode::Trunc: mpz_tdiv_q(q.v, m.v, p.v); break;
      case Mode::Round: {
        // floor((2m + p) / 2p)
        mpz_mul_2exp(m.v, m.v, 1);
        mpz_add(m.v, m.v, p.v);
        mpz_mul_2exp(p.v, p.v, 1);
        mpz_fdiv_q(q.v, m.v, p.v);
        break;
      }
    }
    return fromMpz(q.v, 0);
  }
};

Decimal Decimal::fromScaled(std::int64_t mantissa, std::uint32_t scale) {
  Decimal d;
  d.m_ = mantissa;
  d.scale_ = scale;
  d.normalize();
  return d;
}

Decimal::Big* Decimal::cloneBig(const Big* b) { return new Big(*b); }
void Decimal::freeBig(Big* b) noexcept { delete b; }

void Decimal::assignBig(const Decimal& o) {
  if (o.big_) {
    if (big_) mpz_set(big_->v, o.big_->v);
    else big_ = new Big(*o.big_);
  } else {
    delete big_;
    big_ = nullptr;
  }
}

void Decimal::normalize() {
  if (big_) {
    while (scale_ > 0 && mpz_divisible_ui_p(big_->v, 10)) {
      mpz_divexact_ui(big_->v, big_->v, 10);
      --scale_;
    }
    if (mpz_fits_slong_p(big_->v)) {
      m_ = mpz_get_si(big_->v);
      delete big_;
      big_ = nullptr;
    } else {
      return;
    }
  }
  if (m_ == 0) {
    scale_ = 0;
    return;
  }
  while (scale_ > 0 && m_ % 10 == 0) {
    m_ /= 10;
    --scale_;
  }
}

namespace {
/// Digits of [+-]?digits(.digits)? ; returns false when malformed.
bool splitLexical(std::string_view s, bool allowPoint, bool& neg, std::string_view& intPart,
                  std::string_view& fracPart) {
  std::size_t i = 0;
  neg = false;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) neg = s[i++] == '-';
  std::size_t a = i;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
  intPart = s.substr(a, i - a);
  fracPart = {};
  if (i < s.size() && s[i] == '.') {
    if (!allowPoint) return false;
    std::size_t b = ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    fracPart = s.substr(b, i - b);
    if (intPart.empty() && fracPart.empty()) return false;
  } else if (intPart.empty()) {
    return false;
  }
  return i == s.size();
}

std::optional<Decimal> buildDecimal(bool neg, std::string_view intPart, std::string_view fracPart) {
  while (!intPart.empty() && intPart.front() == '0') intPart.remove_prefix(1);
  while (!fracPart.empty() && fracPart.back() == '0') fracPart.remove_suffix(1);
  std::size_t n = intPart.size() + fracPart.size();
  if (n <= 18) {
    std::int64_t m = 0;
    for (char c : intPart) m = m * 10 + (c - '0');
    for (char c : fracPart) m = m * 10 + (c - '0');
    return Decimal::fromScaled(neg ? -m : m, static_cast<std::uint32_t>(fracPart.size()));
  }
  std::string digits;
  digits.reserve(n + 1);
  digits.append(intPart);
  digits.append(fracPart);
  Z z;
  mpz_set_str(z.v, digits.c_str(), 10);
  if (neg) mpz_neg(z.v, z.v);
  return DecimalImpl::fromMpz(z.v, static_cast<std::uint32_t>(fracPart.size()));
}
}  // namespace

std::optional<Decimal> Decimal::parseInteger(std::string_view s) {
  bool neg;
  std::string_view ip, fp;
  if (!splitLexical(s, false, neg, ip, fp)) return std::nullopt;
  return buildDecimal(neg, ip, fp);
}

std::optional<Decimal> Decimal::parseDecimal(std::string_view s) {
  bool neg;
  std::string_view ip, fp;
  if (!splitLexical(s, true, neg, ip, fp)) return std::nullopt;
  return buildDecimal(neg, ip, fp);
}

std::optional<Decimal> Decimal::parseScientific(std::string_view s) {
  std::size_t e = s.find_first_of("eE");
  std::string_view mantissa = s.substr(0, e);
  long exp = 0;
  if (e != std::string_view::npos) {
    std::string_view ex = s.substr(e + 1);
    if (!ex.empty() && ex[0] == '+') ex.remove_prefix(1);
    auto r = std::from_chars(ex.data(), ex.data() + ex.size(), exp);
    if (ex.empty() || r.ec != std::errc() || r.ptr != ex.data() + ex.size() || exp > 100000 || exp < -100000)
      return std::nullopt;
  }
  bool neg;
  std::string_view ip, fp;
  if (!splitLexical(mantissa, true, neg, ip, fp)) return std::nullopt;
  std::string digits;
  digits.reserve(ip.size() + fp.size() + 8);
  digits.append(ip);
  digits.append(fp);
  // value = digits * 10^(exp - fp.size())
  long shift = exp - static_cast<long>(fp.size());
  if (shift >= 0) {
    digits.append(static_cast<std::size_t>(shift), '0');
    return buildDecimal(neg, digits, {});
  }
  std::size_t fracDigits = static_cast<std::size_t>(-shift);
  if (fracDigits >= digits.size()) {
    std::string frac(fracDigits - digits.size(), '0');
    frac += digits;
    return buildDecimal(neg, {}, frac);
  }
  std::string whole = digits.substr(0, digits.size() - fracDigits);
  std::string frac = digits.substr(digits.size() - fracDigits);
  return buildDecimal(neg, whole, frac);
}

std::optional<Decimal> Decimal::fromDouble(double d) {
  if (!std::isfinite(d)) return std::nullopt;
  if (d == std::trunc(d) && std::fabs(d) < 9.0e18) return Decimal(static_cast<std::int64_t>(d));
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, d, std::chars_format::scientific);
  return parseScientific(std::string_view(buf, static_cast<std::size_t>(res.ptr - buf)));
}

std::optional<Decimal> Decimal::fromFloat(float f) {
  if (!std::isfinite(f)) return std::nullopt;
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, f, std::chars_format::scientific);
  return parseScientific(std::string_view(buf, static_cast<std::size_t>(res.ptr - buf)));
}

int Decimal::sign() const {
  if (big_) return mpz_sgn(big_->v);
  return (m_ > 0) - (m_ < 0);
}

std::optional<std::int64_t> Decimal::toInt64() const {
  if (scale_ != 0 || big_) return std::nullopt;
  return m_;
}

double Decimal::toDouble() const {
  if (!big_) {
    if (scale_ == 0) return static_cast<double>(m_);
    if (scale_ <= 22 && m_ > -(1LL << 53) && m_ < (1LL << 53)) {
      static constexpr double kP[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                        1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                        1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
      return static_cast<double>(m_) / kP[scale_];
    }
  }
  std::string s = toString(false);
  double d = 0;
  std::from_chars(s.data(), s.data() + s.size(), d);
  return d;
}

float Decimal::toFloat() const {
  std::string s = toString(false);
  float f = 0;
  std::from_chars(s.data(), s.data() + s.size(), f);
  return f;
}

Decimal Decimal::operator-() const {
  if (!big_ && m_ != INT64_MIN) return fromScaled(-m_, scale_);
  Z z;
  DecimalImpl::mant(*this, z.v);
  mpz_neg(z.v, z.v);
  return DecimalImpl::fromMpz(z.v, scale_);
}

Decimal operator+(const Decimal& a, const Decimal& b) {
  if (!a.big_ && !b.big_) {
    std::int64_t x = a.m_, y = b.m_, r;
    std::uint32_t s = std::max(a.scale_, b.scale_);
    if (DecimalImpl::scaleUp(x, s - a.scale_, x) && DecimalImpl::scaleUp(y, s - b.scale_, y) &&
        !__builtin_add_overflow(x, y, &r))
      return Decimal::fromScaled(r, s);
  }
  Z A, B;
  std::uint32_t s = DecimalImpl::aligned(a, b, A.v, B.v);
  mpz_add(A.v, A.v, B.v);
  return DecimalImpl::fromMpz(A.v, s);
}

Decimal operator-(const Decimal& a, const Decimal& b) {
  if (!a.big_ && !b.big_) {
    std::int64_t x = a.m_, y = b.m_, r;
    std::uint32_t s = std::max(a.scale_, b.scale_);
    if (DecimalImpl::scaleUp(x, s - a.scale_, x) && DecimalImpl::scaleUp(y, s - b.scale_, y) &&
        !__builtin_sub_overflow(x, y, &r))
      return Decimal::fromScaled(r, s);
  }
  Z A, B;
  std::uint32_t s = DecimalImpl::aligned(a, b, A.v, B.v);
  mpz_sub(A.v, A.v, B.v);
  return DecimalImpl::fromMpz(A.v, s);
}

Decimal operator*(const Decimal& a, const Decimal& b) {
  if (!a.big_ && !b.big_) {
    std::int64_t r;
    if (!__builtin_mul_overflow(a.m_, b.m_, &r)) return Decimal::fromScaled(r, a.scale_ + b.scale_);
  }
  Z A, B;
  DecimalImpl::mant(a, A.v);
  DecimalImpl::mant(b, B.v);
  mpz_mul(A.v, A.v, B.v);
  return DecimalImpl::fromMpz(A.v, a.scale_ + b.scale_);
}

std::optional<Decimal> Decimal::divide(const Decimal& a, const Decimal& b) {
  if (b.isZero()) return std::nullopt;
  if (a.isZero()) return Decimal();
  // a/b = am*10^bs / (bm*10^as); scaled by 10^T: q = am * 10^(bs + T - as) / bm.
  std::uint32_t T = std::max(a.scale_, b.scale_) + kDivisionDigits;
  std::uint32_t e = b.scale_ + T - a.scale_;
  if (!a.big_ && !b.big_ && e <= 38) {
    i128 n;
    if (!__builtin_mul_overflow(static_cast<i128>(a.m_), pow10i128(e), &n)) {
      i128 d = b.m_;
      i128 q = n / d, r = n % d;
      if (r != 0) {
        i128 r2 = r < 0 ? -r : r;
        i128 d2 = d < 0 ? -d : d;
        bool up = r2 * 2 > d2 || (r2 * 2 == d2 && (q & 1) != 0);
        if (up) q += ((n < 0) != (d < 0)) ? -1 : 1;
      }
      return DecimalImpl::fromI128(q, T);
    }
  }
  Z N, D, Q, R;
  DecimalImpl::mant(a, N.v);
  DecimalImpl::mant(b, D.v);
  mulPow10(N.v, e);
  mpz_tdiv_qr(Q.v, R.v, N.v, D.v);
  if (mpz_sgn(R.v) != 0) {
    mpz_abs(R.v, R.v);
    mpz_mul_2exp(R.v, R.v, 1);
    Z Dabs;
    mpz_abs(Dabs.v, D.v);
    int c = mpz_cmp(R.v, Dabs.v);
    if (c > 0 || (c == 0 && mpz_odd_p(Q.v))) {
      if ((mpz_sgn(N.v) < 0) != (mpz_sgn(D.v) < 0)) mpz_sub_ui(Q.v, Q.v, 1);
      else mpz_add_ui(Q.v, Q.v, 1);
    }
  }
  return DecimalImpl::fromMpz(Q.v, T);
}

std::optional<Decimal> Decimal::integerDivide(const Decimal& a, const Decimal& b) {
  if (b.isZero()) return std::nullopt;
  Z A, B;
  DecimalImpl::aligned(a, b, A.v, B.v);
  mpz_tdiv_q(A.v, A.v, B.v);
  return DecimalImpl::fromMpz(A.v, 0);
}

Decimal Decimal::floor() const { return DecimalImpl::toIntegral(*this, DecimalImpl::Mode::Floor); }
Decimal Decimal::ceil() const { return DecimalImpl::toIntegral(*this, DecimalImpl::Mode::Ceil); }
Decimal Decimal::round() const { return DecimalImpl::toIntegral(*this, DecimalImpl::Mode::Round); }
Decimal Decimal::truncate() const { return DecimalImpl::toIntegral(*this, DecimalImpl::Mode::Trunc); }

std::strong_ordering operator<=>(const Decimal& a, const Decimal& b) {
  if (!a.big_ && !b.big_) {
    if (a.scale_ == b.scale_) return a.m_ <=> b.m_;
    int sa = a.sign(), sb = b.sign();
    if (sa != sb) return sa <=> sb;
    std::uint32_t s = std::max(a.scale_, b.scale_);
    std::uint32_t da = s - a.scale_, db = s - b.scale_;
    if (da <= 19 && db <= 19) {
      i128 x = static_cast<i128>(a.m_) * pow10i128(da);
      i128 y = static_cast<i128>(b.m_) * pow10i128(db);
      return x <=> y;
    }
  }
  Z A, B;
  DecimalImpl::aligned(a, b, A.v, B.v);
  int c = mpz_cmp(A.v, B.v);
  return c <=> 0;
}

void Decimal::appendTo(std::string& out, bool forcePoint) const {
  char buf[24];
  std::string_view digits;
  std::string bigDigits;
  bool neg;
  if (big_) {
    neg = mpz_sgn(big_->v) < 0;
    bigDigits.resize(mpz_sizeinbase(big_->v, 10) + 2);
    mpz_get_str(bigDigits.data(), 10, big_->v);
    bigDigits.resize(std::strlen(bigDigits.c_str()));
    digits = bigDigits;
    if (neg) digits.remove_prefix(1);
  } else {
    neg = m_ < 0;
    unsigned long long u = neg ? 0ULL - static_cast<unsigned long long>(m_) : static_cast<unsigned long long>(m_);
    auto r = std::to_chars(buf, buf + sizeof buf, u);
    digits = std::string_view(buf, static_cast<std::size_t>(r.ptr - buf));
  }
  if (neg) out += '-';
  if (scale_ == 0) {
    out += digits;
    if (forcePoint) out += ".0";
    return;
  }
  if (digits.size() <= scale_) {
    out += "0.";
    out.append(scale_ - digits.size(), '0');
    out += digits;
  } else {
    out += digits.substr(0, digits.size() - scale_);
    out += '.';
    out += digits.substr(digits.size() - scale_);
  }
}

std::string Decimal::toString(bool forcePoint) const {
  std::string s;
  appendTo(s, forcePoint);
  return s;
}

}  // namespace rkg::query::expr
