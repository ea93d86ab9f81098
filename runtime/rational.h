#pragma once
// Exact rational numbers for sample times: periods such as 0.01 s or 1/3 s are kept as num/den so that tick
// k's time is computed as k * num / den in one rounding, never by accumulating a floating-point step.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace trellis {

struct Rational {
  std::int64_t num = 0;
  std::int64_t den = 1;  // always > 0, and gcd(num, den) == 1

  static Rational make(std::int64_t num, std::int64_t den);  // normalises; den must be non-zero
  double to_double() const { return static_cast<double>(num) / static_cast<double>(den); }
  bool is_zero() const { return num == 0; }
  std::string to_string() const;  // "1/100", "3", "-1/3"

  friend bool operator==(const Rational&, const Rational&) = default;
};

Rational operator+(Rational a, Rational b);
Rational operator-(Rational a, Rational b);
Rational operator*(Rational a, Rational b);
Rational operator/(Rational a, Rational b);
bool operator<(Rational a, Rational b);

// Greatest common divisor of two positive rationals: the largest q such that a/q and b/q are integers.
Rational gcd(Rational a, Rational b);

// Parses "0.01", "1e-3", "2.5E+1", "7", "1/3" exactly. Returns nothing for anything else (or on overflow).
std::optional<Rational> parse_rational(std::string_view text);

// Exactly how many times q fits in a, if a/q is an integer.
std::optional<std::int64_t> exact_quotient(Rational a, Rational q);

}  // namespace trellis
