// The laws' parameter declarations (P::param_table(), runtime/param_table.h) and check_params(), which code that
// fills a law's struct by hand uses: the same range errors, in the same words, as the loader's for a graph.

#include <gtest/gtest.h>

#include <cmath>

#include "blocks/controller/tracking/lambda_scaling.h"
#include "blocks/controller/tracking/lyapunov.h"
#include "blocks/world/disturbance/disturbance.h"
#include "blocks/world/hmi/force_feedback_stick.h"
#include "blocks/controller/shared/joystick_map.h"
#include "blocks/controller/reference/time_scaling.h"
#include "blocks/controller/reference/waypoint_reference.h"
#include "blocks/controller/safety/cbf.h"
#include "blocks/controller/shared/blend.h"

namespace trellis::laws {
namespace {

TEST(ParamsLaw, DefaultsAreValid) {
  EXPECT_TRUE(check_params(TrackingGains{}).empty());
  EXPECT_TRUE(check_params(LambdaScalingParams{}).empty());
  EXPECT_TRUE(check_params(CbfParams{}).empty());
  EXPECT_TRUE(check_params(JoystickMapParams{}).empty());
  EXPECT_TRUE(check_params(HumanInputParams{}).empty());
  EXPECT_TRUE(check_params(StickAxisParams{}).empty());
  EXPECT_TRUE(check_params(TimeScalingParams{}).empty());
  EXPECT_TRUE(check_params(ReferencePathParams{}).empty());
  EXPECT_TRUE(check_params(DisturbanceParams{}).empty());
}

TEST(ParamsLaw, ErrorsNameFieldValueAndRange) {
  TrackingGains g;
  g.k_x = -1.0;
  g.k_psi = std::nan("");
  const ParamErrors e = check_params(g);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].param(), "k_x");
  EXPECT_STREQ(e[0].what(), "parameter 'k_x' = -1 is out of range: expected a real number in (0, inf) [1/s]");
  EXPECT_EQ(e[1].param(), "k_psi");
  EXPECT_STREQ(e[1].what(), "parameter 'k_psi' = nan is out of range: expected a real number in (0, inf) [rad/s]");
}

// A value the loader could never read from YAML (inf) is rejected as well, although the range has no upper end.
TEST(ParamsLaw, RejectsInfinity) {
  CbfParams c;
  c.K = kInf;
  const ParamErrors e = check_params(c);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].param(), "K");
  EXPECT_STREQ(e[0].what(), "parameter 'K' = inf is out of range: expected a real number in [0, inf) [1/s]");
}

TEST(ParamsLaw, CrossFieldChecks) {
  TimeScalingParams t;
  t.a = 4.0;
  t.e_max = 3.0;
  const ParamErrors e = check_params(t);
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].param(), "e_max");
  EXPECT_STREQ(e[0].what(), "e_max must be greater than a (e_max = 3 [m], a = 4 [m])");
  EXPECT_EQ(t.validate().size(), 1u);  // the cross-field check is the law's own
  TimeScalingParams t2;
  t2.eps_max = 0.5;
  ASSERT_EQ(check_params(t2).size(), 1u);
  EXPECT_NE(std::string(check_params(t2)[0].what()).find("[1, inf)"), std::string::npos);
  EXPECT_TRUE(t2.validate().empty());  // a range is the declaration's, not validate()'s
  CbfParams c;
  c.r_max = 0.0;
  ASSERT_EQ(check_params(c).size(), 1u);
  EXPECT_EQ(check_params(c)[0].param(), "r_max");
  DisturbanceParams d;
  d.min_frequency = 0.4;
  d.max_frequency = 0.3;
  ASSERT_EQ(check_params(d).size(), 1u);
  EXPECT_EQ(check_params(d)[0].param(), "max_frequency");
}

TEST(ParamsLaw, IntegerFieldsMustBeWhole) {
  DisturbanceParams d;
  d.components = 2.5;
  ASSERT_EQ(check_params(d).size(), 1u);
  EXPECT_STREQ(check_params(d)[0].what(),
               "parameter 'components' = 2.5 is out of range: expected an integer in [1, 1000]");
  d.components = 3.0;
  EXPECT_TRUE(check_params(d).empty());
}

// A row's default is the struct's member initializer: the paper's value is written once.
TEST(ParamsLaw, TableDefaultsAreTheStructDefaults) {
  for (const auto& f : CbfParams::param_table()) {
    ASSERT_TRUE(f.spec.default_value.has_value()) << f.spec.name;
    EXPECT_EQ(std::get<double>(*f.spec.default_value), CbfParams{}.*(f.member)) << f.spec.name;
  }
  const ParamSpec& K = CbfParams::param_table().front().spec;
  EXPECT_EQ(K.name, "K");
  EXPECT_EQ(K.unit, "1/s");
  EXPECT_EQ(std::get<double>(*K.default_value), 0.08);  // Table III
}

TEST(ParamsLaw, IntervalDescribe) {
  EXPECT_EQ(Interval::closed(1.0, 10.0).str(), "[1, 10]");
  EXPECT_EQ(Interval::at_least(0).str(), "[0, inf)");
  EXPECT_EQ(Interval::above(0).str(), "(0, inf)");
  EXPECT_FALSE(Interval::above(0).contains(0.0));
  EXPECT_TRUE(Interval::at_least(0).contains(0.0));
  EXPECT_FALSE(Interval::at_least(0).contains(std::nan("")));
  static_assert(Interval::closed(0, 1).contains(0.5), "intervals are usable in constant expressions");
}

}  // namespace
}  // namespace trellis::laws
