#include <gtest/gtest.h>

#include <cmath>

#include "blocks/controller/tracking/lambda_scaling.h"
#include "blocks/controller/tracking/lyapunov.h"
#include "blocks/world/hmi/force_feedback_stick.h"
#include "blocks/controller/shared/joystick_map.h"
#include "blocks/controller/reference/time_scaling.h"
#include "blocks/controller/reference/waypoint_reference.h"
#include "blocks/controller/safety/cbf.h"
#include "blocks/controller/shared/blend.h"

namespace trellis::laws {
namespace {

TEST(ParamsLaw, DefaultsAreValid) {
  EXPECT_TRUE(TrackingGains{}.validate().empty());
  EXPECT_TRUE(LambdaScalingParams{}.validate().empty());
  EXPECT_TRUE(CbfParams{}.validate().empty());
  EXPECT_TRUE(JoystickMapParams{}.validate().empty());
  EXPECT_TRUE(HumanInputParams{}.validate().empty());
  EXPECT_TRUE(StickAxisParams{}.validate().empty());
  EXPECT_TRUE(TimeScalingParams{}.validate().empty());
  EXPECT_TRUE(ReferencePathParams{}.validate().empty());
}

TEST(ParamsLaw, ErrorsNameFieldValueAndRange) {
  TrackingGains g;
  g.k_x = -1.0;
  g.k_psi = std::nan("");
  const ParamErrors e = g.validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e[0].field, "k_x");
  EXPECT_EQ(e[0].message, "k_x = -1 [1/s] is outside the valid range (0, inf)");
  EXPECT_EQ(e[1].field, "k_psi");
}

TEST(ParamsLaw, CrossFieldChecks) {
  TimeScalingParams t;
  t.a = 4.0;
  t.e_max = 3.0;
  const ParamErrors e = t.validate();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_EQ(e[0].field, "e_max");
  TimeScalingParams t2;
  t2.eps_max = 0.5;
  ASSERT_EQ(t2.validate().size(), 1u);
  EXPECT_NE(t2.validate()[0].message.find("[1, inf)"), std::string::npos);
  CbfParams c;
  c.r_max = 0.0;
  ASSERT_EQ(c.validate().size(), 1u);
  EXPECT_EQ(c.validate()[0].field, "r_max");
}

TEST(ParamsLaw, IntervalDescribe) {
  EXPECT_EQ(Interval::closed(1.0, 10.0).describe(), "[1, 10]");
  EXPECT_EQ(Interval::non_negative().describe(), "[0, inf)");
  EXPECT_FALSE(Interval::positive().contains(0.0));
  EXPECT_TRUE(Interval::non_negative().contains(0.0));
  EXPECT_FALSE(Interval::non_negative().contains(std::nan("")));
}

}  // namespace
}  // namespace trellis::laws
