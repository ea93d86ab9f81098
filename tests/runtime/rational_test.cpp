#include <gtest/gtest.h>

#include <cstdint>
#include <stdexcept>

#include "runtime/rational.h"

namespace trellis {
namespace {

TEST(Rational, ParsesDecimalsExactly) {
  EXPECT_EQ(parse_rational("0.01"), (Rational{1, 100}));
  EXPECT_EQ(parse_rational("1e-3"), (Rational{1, 1000}));
  EXPECT_EQ(parse_rational("2.5E+1"), (Rational{25, 1}));
  EXPECT_EQ(parse_rational("-0.5"), (Rational{-1, 2}));
  EXPECT_EQ(parse_rational("1/3"), (Rational{1, 3}));
  EXPECT_EQ(parse_rational("0.1/3"), (Rational{1, 30}));
  EXPECT_EQ(parse_rational("7"), (Rational{7, 1}));
}

TEST(Rational, RejectsMalformedText) {
  for (const char* bad : {"", ".", "abc", "1e", "1/0", "0.1s", "1e99", "--1"}) EXPECT_FALSE(parse_rational(bad)) << bad;
}

TEST(Rational, GcdAndQuotient) {
  EXPECT_EQ(gcd(Rational{1, 100}, Rational{1, 3}), (Rational{1, 300}));
  EXPECT_EQ(gcd(Rational{1, 10}, Rational{1, 20}), (Rational{1, 20}));
  EXPECT_EQ(exact_quotient(Rational{1, 10}, Rational{1, 100}), 10);
  EXPECT_FALSE(exact_quotient(Rational{15, 1000}, Rational{1, 100}));
}

TEST(Rational, ArithmeticNormalises) {
  EXPECT_EQ(Rational::make(2, -4), (Rational{-1, 2}));
  EXPECT_EQ((Rational{1, 3} + Rational{1, 6}), (Rational{1, 2}));
  EXPECT_EQ((Rational{1, 3} * Rational{3, 7}), (Rational{1, 7}));
  EXPECT_TRUE((Rational{1, 3} < Rational{1, 2}));
}

// Results that 64 bits cannot hold are std::overflow_error (the compiler reports them where the value was
// written), never a wrapped value; text too large for 64 bits does not parse.
TEST(Rational, OverflowIsReportedNeverWrapped) {
  constexpr std::int64_t big = INT64_MAX;
  EXPECT_THROW((Rational{big, 1} + Rational{big, 1}), std::overflow_error);
  EXPECT_THROW((Rational{-big, 1} - Rational{big, 1}), std::overflow_error);
  EXPECT_THROW((Rational{big, 1} / Rational{1, 100}), std::overflow_error);
  EXPECT_THROW(gcd(Rational{1, 10000019}, Rational{1, 10000079 * std::int64_t{10000103}}), std::overflow_error);
  EXPECT_EQ(parse_rational("9223372036854775807"), (Rational{big, 1}));
  for (const char* bad : {"9223372036854775808", "999999999999999999999999999999e18", "1e18/1e-18"})
    EXPECT_FALSE(parse_rational(bad)) << bad;
  EXPECT_EQ(parse_rational("100000000000000000000e-10"), (Rational{10000000000, 1}));
}

}  // namespace
}  // namespace trellis
