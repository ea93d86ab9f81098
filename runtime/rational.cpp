#include "runtime/rational.h"

#include <cctype>
#include <numeric>
#include <stdexcept>

#include "runtime/checked_int.h"

namespace trellis {
namespace {

__extension__ typedef __int128 i128;  // wide enough for products of two int64 values

[[noreturn]] void overflow() { throw std::overflow_error("rational arithmetic overflow"); }

std::int64_t narrow(i128 v) {
  if (v > INT64_MAX || v < INT64_MIN) overflow();
  return static_cast<std::int64_t>(v);
}

// Products of two int64 values always fit in 128 bits; their sums, and the parser's powers of ten, are checked.
i128 add(i128 a, i128 b) {
  const auto r = checked_add(a, b);
  if (!r) overflow();
  return *r;
}

Rational make_wide(i128 num, i128 den) {
  if (den == 0) throw std::domain_error("rational with zero denominator");
  if (den < 0) {
    num = -num;  // both are products or sums of int64 values, far from the i128 minimum
    den = -den;
  }
  i128 a = num < 0 ? -num : num;
  i128 b = den;
  while (b != 0) {
    i128 t = a % b;
    a = b;
    b = t;
  }
  const i128 g = a == 0 ? 1 : a;
  return Rational{narrow(num / g), narrow(den / g)};
}

}  // namespace

Rational Rational::make(std::int64_t num, std::int64_t den) { return make_wide(num, den); }

std::string Rational::to_string() const {
  if (den == 1) return std::to_string(num);
  return std::to_string(num) + "/" + std::to_string(den);
}

Rational operator+(Rational a, Rational b) {
  return make_wide(add(static_cast<i128>(a.num) * b.den, static_cast<i128>(b.num) * a.den),
                   static_cast<i128>(a.den) * b.den);
}
Rational operator-(Rational a, Rational b) { return a + Rational{-b.num, b.den}; }
Rational operator*(Rational a, Rational b) {
  return make_wide(static_cast<i128>(a.num) * b.num, static_cast<i128>(a.den) * b.den);
}
Rational operator/(Rational a, Rational b) {
  return make_wide(static_cast<i128>(a.num) * b.den, static_cast<i128>(a.den) * b.num);
}
bool operator<(Rational a, Rational b) {
  return static_cast<i128>(a.num) * b.den < static_cast<i128>(b.num) * a.den;
}

Rational gcd(Rational a, Rational b) {
  // gcd(p/q, r/s) = gcd(p*s, r*q) / (q*s), then normalised.
  const std::int64_t g = std::gcd(narrow(static_cast<i128>(a.num) * b.den), narrow(static_cast<i128>(b.num) * a.den));
  return make_wide(g, static_cast<i128>(a.den) * b.den);
}

std::optional<Rational> parse_rational(std::string_view s) {
  try {
    if (const auto slash = s.find('/'); slash != std::string_view::npos) {
      const auto num = parse_rational(s.substr(0, slash));
      const auto den = parse_rational(s.substr(slash + 1));
      if (!num || !den || den->is_zero()) return std::nullopt;
      return *num / *den;
    }
    std::size_t i = 0;
    bool negative = false;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) negative = s[i++] == '-';
    i128 mantissa = 0;
    int scale = 0;  // value = mantissa * 10^scale
    int digits = 0;
    bool seen_point = false;
    for (; i < s.size(); ++i) {
      const char c = s[i];
      if (std::isdigit(static_cast<unsigned char>(c))) {
        if (++digits > 30) return std::nullopt;
        mantissa = mantissa * 10 + (c - '0');
        if (seen_point) --scale;
      } else if (c == '.' && !seen_point) {
        seen_point = true;
      } else {
        break;
      }
    }
    if (digits == 0) return std::nullopt;
    if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
      ++i;
      bool exp_negative = false;
      if (i < s.size() && (s[i] == '+' || s[i] == '-')) exp_negative = s[i++] == '-';
      int exponent = 0;
      int exp_digits = 0;
      for (; i < s.size() && std::isdigit(static_cast<unsigned char>(s[i])); ++i, ++exp_digits) {
        exponent = exponent * 10 + (s[i] - '0');
        if (exponent > 30) return std::nullopt;
      }
      if (exp_digits == 0) return std::nullopt;
      scale += exp_negative ? -exponent : exponent;
    }
    if (i != s.size() || scale > 18 || scale < -18) return std::nullopt;
    i128 num = negative ? -mantissa : mantissa;
    i128 den = 1;
    for (int k = 0; k < scale; ++k) {
      const auto scaled = checked_mul(num, i128{10});
      if (!scaled) return std::nullopt;
      num = *scaled;
    }
    for (int k = 0; k > scale; --k) den *= 10;
    return make_wide(num, den);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<std::int64_t> exact_quotient(Rational a, Rational q) {
  if (q.is_zero()) return std::nullopt;
  const Rational r = a / q;
  if (r.den != 1) return std::nullopt;
  return r.num;
}

}  // namespace trellis
