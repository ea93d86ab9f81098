#include <gtest/gtest.h>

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

}  // namespace
}  // namespace trellis
