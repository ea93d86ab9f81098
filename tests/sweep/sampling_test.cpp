// Run k's values depend on the campaign seed and k alone, and every distribution draws inside its support with
// the moments it promises.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "apps/trellis/sweep/sampling.h"

namespace {

using namespace trellis::sweep;
using Kind = Distribution::Kind;

Campaign campaign_of(std::vector<VariedParam> vary, std::int64_t samples = 1, std::uint64_t seed = 5) {
  Campaign c;
  c.vary = std::move(vary);
  c.samples = samples;
  c.seed = seed;
  return c;
}

Distribution uniform(double low, double high) {
  Distribution d;
  d.kind = Kind::Uniform;
  d.low = low;
  d.high = high;
  return d;
}

Distribution grid(std::vector<std::string> values) {
  Distribution d;
  d.kind = Kind::Grid;
  d.values = std::move(values);
  return d;
}

TEST(Sampling, RunKIsTheSameWhateverWasDrawnBefore) {
  const Campaign c = campaign_of({{"a.x", uniform(0, 1), {}}, {"a.y", uniform(-5, 5), {}}}, 100);
  const std::vector<std::string> forward = values_of_run(c, 37);
  for (std::int64_t k = 99; k >= 0; --k) values_of_run(c, k);  // any order, any number of draws
  EXPECT_EQ(values_of_run(c, 37), forward);
  EXPECT_NE(values_of_run(c, 36), forward);
  EXPECT_EQ(run_seed(5, 37), run_seed(5, 37));
  EXPECT_NE(run_seed(5, 37), run_seed(6, 37));
  EXPECT_LT(run_seed(5, 37), std::uint64_t{1} << 53);
}

TEST(Sampling, ValuesReadBackToTheSameDouble) {
  const Campaign c = campaign_of({{"a.x", uniform(0, 1), {}}}, 50);
  for (std::int64_t k = 0; k < 50; ++k) {
    const std::string text = values_of_run(c, k)[0];
    EXPECT_EQ(number_text(std::strtod(text.c_str(), nullptr)), text);
  }
}

TEST(Sampling, GridsEnumerateEveryCombinationWithTheLastFastest) {
  const Campaign c = campaign_of({{"a.x", grid({"1", "2"}), {}}, {"a.y", grid({"p", "q", "r"}), {}}}, 2);
  ASSERT_EQ(c.run_count(), 12);
  std::set<std::pair<std::string, std::string>> seen;
  for (std::int64_t k = 0; k < 12; ++k) {
    const auto v = values_of_run(c, k);
    seen.insert({v[0], v[1]});
  }
  EXPECT_EQ(seen.size(), 6u);
  EXPECT_EQ(values_of_run(c, 0), (std::vector<std::string>{"1", "p"}));
  EXPECT_EQ(values_of_run(c, 1), (std::vector<std::string>{"1", "p"}));  // the second sample of grid point 0
  EXPECT_EQ(values_of_run(c, 2), (std::vector<std::string>{"1", "q"}));
  EXPECT_EQ(values_of_run(c, 6), (std::vector<std::string>{"2", "p"}));
}

TEST(Sampling, DistributionsStayInsideTheirSupportWithTheirMoments) {
  Distribution integer = uniform(-2, 3);
  integer.kind = Kind::Integer;
  Distribution normal;
  normal.kind = Kind::Normal;
  normal.mean = 1.0;
  normal.std_dev = 0.5;
  Distribution bounded = normal;
  bounded.bounded = true;
  bounded.low = 0.8;
  bounded.high = 2.0;
  Distribution choice = grid({"left", "right", "none"});
  choice.kind = Kind::Choice;
  const int n = 20000;
  const Campaign c = campaign_of({{"u", uniform(2, 4), {}}, {"i", integer, {}}, {"n", normal, {}}, {"b", bounded, {}},
                                  {"c", choice, {}}}, n);
  double sum_u = 0, sum_n = 0, sum_n2 = 0;
  std::set<std::string> integers, choices;
  for (std::int64_t k = 0; k < n; ++k) {
    const auto v = values_of_run(c, k);
    const double u = std::stod(v[0]), nn = std::stod(v[2]), b = std::stod(v[3]);
    ASSERT_GE(u, 2.0);
    ASSERT_LE(u, 4.0);
    ASSERT_GE(b, 0.8);
    ASSERT_LE(b, 2.0);
    integers.insert(v[1]);
    choices.insert(v[4]);
    sum_u += u;
    sum_n += nn;
    sum_n2 += nn * nn;
  }
  EXPECT_EQ(integers, (std::set<std::string>{"-2", "-1", "0", "1", "2", "3"}));
  EXPECT_EQ(choices, (std::set<std::string>{"left", "right", "none"}));
  // Means and spread within about five standard errors (the draws are fixed by the seed: no flakiness).
  EXPECT_NEAR(sum_u / n, 3.0, 5 * (2 / std::sqrt(12.0)) / std::sqrt(n));
  const double mean = sum_n / n;
  EXPECT_NEAR(mean, 1.0, 5 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum_n2 / n - mean * mean), 0.5, 0.02);
}

TEST(Sampling, RelativeValuesAddToTheirBase) {
  Distribution offset = uniform(1, 2);
  Distribution relative;
  relative.kind = Kind::Relative;
  relative.relative_to = 0;
  relative.offset = std::make_shared<Distribution>(offset);
  const Campaign c = campaign_of({{"t_start", uniform(10, 20), {}}, {"t_end", relative, {}}}, 200);
  for (std::int64_t k = 0; k < 200; ++k) {
    const auto v = values_of_run(c, k);
    const double gap = std::stod(v[1]) - std::stod(v[0]);
    ASSERT_GE(gap, 1.0 - 1e-12);
    ASSERT_LE(gap, 2.0 + 1e-12);
  }
}

TEST(Sampling, TheAssignmentsCarryTheDerivedSeedUnlessTheSeedIsVaried) {
  Campaign c = campaign_of({{"a.x", uniform(0, 1), {}}}, 3);
  c.sets = {"clock.duration=5"};
  const auto sets = assignments_of_run(c, 2);
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(sets[0], "clock.duration=5");
  EXPECT_EQ(sets[2], "seed=" + std::to_string(run_seed(5, 2)));
  c.vary.push_back({"seed", grid({"1", "2", "3"}), {}});
  EXPECT_EQ(assignments_of_run(c, 2).back().rfind("seed=", 0), 0u);
  EXPECT_EQ(assignments_of_run(c, 2).size(), 3u);  // the varied seed, no derived one
}

TEST(Sampling, NormalMassIsTheProbabilityInsideTheBounds) {
  EXPECT_NEAR(normal_mass(0, 1, -1, 1), 0.6826894921370859, 1e-12);
  EXPECT_NEAR(normal_mass(0, 1, -INFINITY, 0), 0.5, 1e-15);
  EXPECT_LT(normal_mass(0, 1, 6, 7), 1e-8);
}

}  // namespace
