// The paper's controller blocks through BlockHarness: each passes its law's numbers through (compared with the
// law function itself), reports parameter errors with the field and its valid range, and survives non-finite
// inputs as its documentation says.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "blocks/controller/tracking/body_error.h"
#include "blocks/controller/tracking/lambda_scaling.h"
#include "blocks/controller/tracking/lyapunov.h"
#include "blocks/world/hmi/force_feedback_stick.h"
#include "blocks/controller/shared/joystick_map.h"
#include "blocks/controller/reference/time_scaling.h"
#include "blocks/controller/reference/waypoint_reference.h"
#include "blocks/controller/safety/cbf.h"
#include "blocks/controller/shared/blend.h"
#include "runtime/block_harness.h"
#include "runtime/diagnostics.h"

namespace trellis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The loader's message for these parameters, or "" when they are valid.
std::string error_of(const std::string& type, const std::string& params, HarnessOptions options = {}) {
  try {
    BlockHarness b(type, params, options);
  } catch (const GraphError& e) {
    return e.what();
  }
  return "";
}

HarnessOptions every(double period) {
  HarnessOptions o;
  o.period = period;
  return o;
}

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

class Rng {
 public:
  explicit Rng(unsigned seed) : gen_(seed) {}
  double operator()(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }

 private:
  std::mt19937_64 gen_;
};

// ---------------------------------------------------------------- reference.waypoints

TEST(ReferenceWaypoints, PassesTheLawsSampleThroughWithTheFeedForwardScaledByTheRate) {
  BlockHarness b("reference.waypoints", "{waypoints: [[0, 0], [5, 2], [10, 0], [15, 3]], u_d: 0.8}");
  const std::vector<laws::Waypoint> wp{{0, 0}, {5, 2}, {10, 0}, {15, 3}};
  const laws::WaypointReference law(wp, laws::ReferencePathParams{0.8});
  b.initialize();
  for (const double h : {0.0, 1.3, 7.7, 12.0, 40.0}) {
    for (const double rate : {1.0, 0.4, 0.0}) {
      b.set_input("h", {h});
      b.set_input("rate", {rate});
      b.step(0.0);
      const laws::ReferenceSample s = law.sample(h);
      EXPECT_EQ(b.output("pose_d")[0], s.pose.x);
      EXPECT_EQ(b.output("pose_d")[1], s.pose.y);
      EXPECT_EQ(b.output("pose_d")[2], s.pose.psi);
      EXPECT_EQ(b.output("rates")[0], s.u_d * rate);
      EXPECT_EQ(b.output("rates")[1], s.r_d * rate);
      EXPECT_EQ(b.output("finished")[0], s.finished ? 1.0 : 0.0);
    }
  }
  EXPECT_EQ(b.output("finished")[0], 1.0);  // h = 40 s is beyond the end
}

TEST(ReferenceWaypoints, StraightLineWithOffsetIsAnalytic) {
  BlockHarness b("reference.waypoints", "{waypoints: [{x: 0, y: 0}, {x: 10, y: 0}], u_d: 0.5, offset: [1, 10]}");
  b.initialize();
  EXPECT_DOUBLE_EQ(b.output("pose_d")[0], 1.0);  // initial output: h = 0
  EXPECT_DOUBLE_EQ(b.output("pose_d")[1], 10.0);
  b.set_input("h", {4.0});
  b.set_input("rate", {0.5});
  b.step(0.0);
  EXPECT_NEAR(b.output("pose_d")[0], 3.0, 1e-9);
  EXPECT_DOUBLE_EQ(b.output("pose_d")[1], 10.0);
  EXPECT_DOUBLE_EQ(b.output("pose_d")[2], 0.0);
  EXPECT_DOUBLE_EQ(b.output("rates")[0], 0.25);
  EXPECT_DOUBLE_EQ(b.output("rates")[1], 0.0);
}

TEST(ReferenceWaypoints, NonFiniteHHoldsTheLastReferenceWithoutFeedForward) {
  BlockHarness b("reference.waypoints", "{waypoints: [[0, 0], [10, 0]]}");
  b.initialize();
  b.set_input("h", {2.0});
  b.set_input("rate", {1.0});
  b.step(0.0);
  const double x = b.output("pose_d")[0];
  b.set_input("h", {kNaN});
  b.step(0.01);
  EXPECT_EQ(b.output("pose_d")[0], x);
  EXPECT_EQ(b.output("rates")[0], 0.0);
  b.set_input("h", {3.0});
  b.set_input("rate", {std::numeric_limits<double>::infinity()});
  b.step(0.02);
  EXPECT_EQ(b.output("rates")[0], 0.0);  // a non-finite rate counts as 0
  EXPECT_NEAR(b.output("pose_d")[0], 2.1, 1e-9);
}

TEST(ReferenceWaypoints, ReadsACsvFileAndShiftsIt) {
  const auto path = std::filesystem::temp_directory_path() / "trellis_ctrl_waypoints.csv";
  std::ofstream(path) << "x,y\n# a line along y\n0, 0\n0, 10\n";
  BlockHarness b("reference.waypoints", "{file: '" + path.string() + "', offset: [2, 0], u_d: 1}");
  b.initialize();
  b.set_input("h", {5.0});
  b.set_input("rate", {1.0});
  b.step(0.0);
  EXPECT_NEAR(b.output("pose_d")[0], 2.0, 1e-9);
  EXPECT_NEAR(b.output("pose_d")[1], 5.0, 1e-9);
  EXPECT_NEAR(b.output("pose_d")[2], M_PI / 2, 1e-12);
  std::filesystem::remove(path);
}

TEST(ReferenceWaypoints, ParameterErrorsNameTheFieldAndWhatIsExpected) {
  const auto bad = std::filesystem::temp_directory_path() / "trellis_ctrl_bad_waypoints.csv";
  std::ofstream(bad) << "x,y\n0,0\n1;2\n";
  const std::string csv = error_of("reference.waypoints", "{file: '" + bad.string() + "'}");
  EXPECT_CONTAINS(csv, "parameter 'file'");
  EXPECT_CONTAINS(csv, bad.string() + ":3:");  // the reader's file:line
  std::filesystem::remove(bad);
  EXPECT_CONTAINS(error_of("reference.waypoints", "{}"), "parameter 'waypoints': no waypoints");
  EXPECT_CONTAINS(error_of("reference.waypoints", "{waypoints: [[0, 0], [1, 0]], file: x.csv}"),
                  "parameter 'file': give the waypoints either inline");
  EXPECT_CONTAINS(error_of("reference.waypoints", "{waypoints: [[0, 0]]}"), "needs at least 2 waypoints");
  EXPECT_CONTAINS(error_of("reference.waypoints", "{waypoints: [[0, 0], [0, 0], [1, 0]]}"), "parameter 'waypoints'");
  EXPECT_CONTAINS(error_of("reference.waypoints", "{waypoints: [[0, 0], [1, 0]], u_d: 0}"),
                  "parameter 'u_d' = 0 is out of range: expected a real number in (0, inf) [m/s]");
  EXPECT_CONTAINS(error_of("reference.waypoints", "{waypoints: [[0, 0, 1], [1, 0, 1]]}"), "columns");
  EXPECT_CONTAINS(error_of("reference.waypoints", "{file: /nonexistent/w.csv}"), "cannot open");
}

// ---------------------------------------------------------------- reference.time_scale

TEST(ReferenceTimeScale, AdvancesHByTheLawsEpsilonInUpdate) {
  BlockHarness b("reference.time_scale", "{frame: body}", every(0.01));
  b.initialize();
  EXPECT_EQ(b.output("h")[0], 0.0);
  EXPECT_EQ(b.output("epsilon")[0], 1.0);
  laws::TimeScalingParams law;  // the defaults of the block are the law's (Fig. 4)
  Rng rng(3);
  double h = 0.0;
  for (int k = 0; k < 200; ++k) {
    const laws::BodyError e{rng(-6, 6), rng(-6, 6), rng(-3, 3)};
    b.set_input("error", {e.x, e.y, e.psi});
    b.output_at(k * 0.01);
    EXPECT_EQ(b.output("h")[0], h);  // output() does not read the error
    b.update_at(k * 0.01);
    const double eps = laws::time_scale_factor(e, law);
    h = laws::advance_time_parameter(h, eps, 0.01);
    b.output_at((k + 1) * 0.01);
    EXPECT_EQ(b.output("epsilon")[0], eps);
    EXPECT_EQ(b.output("h")[0], h);
  }
}

TEST(ReferenceTimeScale, ReferenceFrameJudgesAheadAlongThePath) {
  BlockHarness body("reference.time_scale", "{frame: body}", every(0.01));
  BlockHarness ref("reference.time_scale", "{}", every(0.01));
  // The robot faces away from the reference heading (psi~ = pi) with the reference 5 m in front of its nose:
  // in the body frame that is "reference ahead" (slow down); along the path the robot is ahead (speed up).
  for (BlockHarness* b : {&body, &ref}) {
    b->initialize();
    b->set_input("error", {5.0, 0.0, M_PI});
    b->step(0.0);
    b->output_at(0.01);
  }
  EXPECT_LT(body.output("epsilon")[0], 0.01);
  EXPECT_GT(ref.output("epsilon")[0], 1.2);
  const laws::TimeScalingParams law;
  EXPECT_NEAR(ref.output("epsilon")[0], laws::time_scale_factor(laws::BodyError{-5.0, 0.0, M_PI}, law), 1e-12);
}

TEST(ReferenceTimeScale, ActiveFlagSpeedUpDisabledModeAndMonotoneH) {
  BlockHarness b("reference.time_scale", "{}", every(0.01));
  b.initialize();
  auto eps_for = [&](std::vector<double> e) {
    b.set_input("error", e);
    b.step(0.0);
    b.output_at(0.01);
    return b.output("epsilon")[0];
  };
  EXPECT_NEAR(eps_for({0, 0, 0}), 1.0, 1e-7);
  EXPECT_EQ(b.output("active")[0], 0.0);  // eps(0) = 1 - 1.5e-8 counts as inactive
  EXPECT_NEAR(eps_for({3, 0, 0}), 0.5, 1e-12);  // Fig. 4: epsilon(rho) = 1/2
  EXPECT_EQ(b.output("active")[0], 1.0);
  EXPECT_GT(eps_for({-6, 0, 0}), 1.2);  // robot ahead: speed-up toward eps_max = 1.25
  EXPECT_EQ(b.output("active")[0], 1.0);
  const double h = b.output("h")[0];
  EXPECT_EQ(eps_for({kNaN, 0, 0}), 0.0);  // unknown error: the reference freezes
  EXPECT_EQ(b.output("h")[0], h);

  BlockHarness off("reference.time_scale", "{enabled: false, h0: 2}", every(0.01));
  off.initialize();
  EXPECT_EQ(off.output("h")[0], 2.0);
  for (int k = 0; k < 100; ++k) {
    off.set_input("error", {10.0, 10.0, 1.0});
    off.step(k * 0.01);
  }
  off.output_at(1.0);
  EXPECT_NEAR(off.output("h")[0], 3.0, 1e-12);
  EXPECT_EQ(off.output("epsilon")[0], 1.0);
  EXPECT_EQ(off.output("active")[0], 0.0);
}

TEST(ReferenceTimeScale, ErrorsAndConfiguration) {
  EXPECT_CONTAINS(error_of("reference.time_scale", "{a: 3, e_max: 2}"), "parameter 'e_max': e_max must be greater than a");
  EXPECT_CONTAINS(error_of("reference.time_scale", "{a: -1}"),
                  "parameter 'a' = -1 is out of range: expected a real number in [0, inf) [m]");
  EXPECT_CONTAINS(error_of("reference.time_scale", "{eps_max: 0.5}"), "parameter 'eps_max' = 0.5 is out of range");
  EXPECT_CONTAINS(error_of("reference.time_scale", "{mode: faster}"), "one of: lead_aware, printed");
  BlockHarness b("reference.time_scale", "{}");  // no period
  EXPECT_THROW(b.check(), std::invalid_argument);
  BlockHarness ok("reference.time_scale", "{}", every(0.01));
  EXPECT_EQ(ok.declarations().inputs()[0].feedthrough, Feedthrough::None);
}

// ---------------------------------------------------------------- control.body_error

TEST(ControlBodyError, PassesTheLawThrough) {
  BlockHarness b("control.body_error");
  Rng rng(5);
  for (int i = 0; i < 100; ++i) {
    const laws::Pose2 p{rng(-20, 20), rng(-20, 20), rng(-3.1, 3.1)}, q{rng(-20, 20), rng(-20, 20), rng(-3.1, 3.1)};
    b.set_input("pose", {p.x, p.y, p.psi});
    b.set_input("pose_d", {q.x, q.y, q.psi});
    b.step(0.0);
    const laws::BodyError e = laws::body_frame_error(q, p);
    EXPECT_EQ(b.output("error")[0], e.x);
    EXPECT_EQ(b.output("error")[1], e.y);
    EXPECT_EQ(b.output("error")[2], e.psi);
    EXPECT_NEAR(b.output("e_xy")[0], std::hypot(q.x - p.x, q.y - p.y), 1e-9);  // Eq. (47) in the world frame
  }
  b.set_input("pose", {0, 0, M_PI / 2});
  b.set_input("pose_d", {0, 2, -M_PI / 2 + 0.1});
  b.step(0.0);
  EXPECT_NEAR(b.output("error")[0], 2.0, 1e-12);  // 2 m ahead of a robot facing +y
  EXPECT_NEAR(b.output("error")[2], -M_PI + 0.1, 1e-12);  // wrapped
  b.set_input("pose", {kNaN, 0, 0});
  b.step(0.0);
  EXPECT_TRUE(std::isnan(b.output("e_xy")[0]));
}

// ---------------------------------------------------------------- control.lambda

TEST(ControlLambda, PassesTheLawThroughAndCanBeDisabled) {
  BlockHarness b("control.lambda", "{c: 0.7}");
  BlockHarness off("control.lambda", "{c: 0.7, enabled: false}");
  Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    const laws::BodyError e{rng(-8, 8), rng(-8, 8), rng(-3.1, 3.1)};
    for (BlockHarness* h : {&b, &off}) {
      h->set_input("error", {e.x, e.y, e.psi});
      h->step(0.0);
    }
    const laws::LambdaScaling s = laws::lambda_scaling(e, laws::LambdaScalingParams{0.7});
    EXPECT_EQ(b.output("lambda")[0], s.lambda);
    EXPECT_EQ(b.output("V")[0], s.V);
    EXPECT_EQ(b.output("V_lambda")[0], s.V_lambda);
    EXPECT_EQ(b.output("active")[0], s.active ? 1.0 : 0.0);
    EXPECT_EQ(off.output("lambda")[0], 1.0);
    EXPECT_EQ(off.output("V")[0], s.V);
    EXPECT_EQ(off.output("active")[0], 0.0);
  }
  b.set_input("error", {kNaN, 0, 0});
  b.step(0.0);
  EXPECT_TRUE(std::isnan(b.output("lambda")[0]));
  EXPECT_EQ(b.output("active")[0], 0.0);
  EXPECT_CONTAINS(error_of("control.lambda", "{c: 0}"),
                  "parameter 'c' = 0 is out of range: expected a real number in (0, inf)");
}

// ---------------------------------------------------------------- control.lyapunov

TEST(ControlLyapunov, PassesLaws6And18Through) {
  BlockHarness b("control.lyapunov", "{k_x: 0.6, k_psi: 1.7}");
  const laws::TrackingGains g{0.6, 1.7};
  Rng rng(11);
  for (int i = 0; i < 200; ++i) {
    const laws::BodyError e{rng(-8, 8), rng(-8, 8), rng(-3.1, 3.1)};
    const laws::ReferenceRates ff{rng(0, 1), rng(-1, 1)};
    const double lambda = i % 2 ? 1.0 : rng(1, 10);
    b.set_input("error", {e.x, e.y, e.psi});
    b.set_input("rates", {ff.u_d, ff.r_d});
    b.set_input("lambda", {lambda});
    b.step(0.0);
    const laws::VelocityCommand u = laws::scaled_tracking_law(e, ff, g, lambda);
    EXPECT_EQ(b.output("u")[0], u.u);
    EXPECT_EQ(b.output("u")[1], u.r);
    if (lambda == 1.0) {
      const laws::VelocityCommand u6 = laws::lyapunov_tracking_law(e, ff, g);
      EXPECT_NEAR(b.output("u")[0], u6.u, 1e-12);
      EXPECT_NEAR(b.output("u")[1], u6.r, 1e-12);
    }
  }
  // Analytic: 1 m to the left, on heading, u_d = 0.7: u = 0.7, r = y~ u_d = 0.7 (erratum 1).
  b.set_input("error", {0, 1, 0});
  b.set_input("rates", {0.7, 0});
  b.set_input("lambda", {1});
  b.step(0.0);
  EXPECT_DOUBLE_EQ(b.output("u")[0], 0.7);
  EXPECT_DOUBLE_EQ(b.output("u")[1], 0.7);
  b.set_input("lambda", {kNaN});
  b.step(0.0);  // does not crash; NaN passes
  EXPECT_TRUE(std::isnan(b.output("u")[1]));
}

TEST(ControlLyapunov, WarnsWhichGuaranteeTheGainsGiveUp) {
  BlockHarness table3("control.lyapunov", "{}");
  ASSERT_EQ(table3.declarations().warnings().size(), 1u);
  EXPECT_CONTAINS(table3.declarations().warnings()[0], "GIVEN UP for 1 < lambda <= 1.71");
  EXPECT_CONTAINS(table3.declarations().warnings()[0], "Re-derived");
  BlockHarness strong("control.lyapunov", "{k_x: 1.2}");
  EXPECT_TRUE(strong.declarations().warnings().empty());
  BlockHarness weak("control.lyapunov", "{k_x: 0.4}");
  EXPECT_CONTAINS(weak.declarations().warnings()[0], "Theorem 1 (law (6), needs k_x > 1/2 and k_psi > 1/2): GIVEN UP");
  BlockHarness small("control.lyapunov", "{guarantee_error: [0.5, 0.5, 0.1]}");
  EXPECT_TRUE(small.declarations().warnings().empty());  // the scaling never activates for that error
  EXPECT_CONTAINS(error_of("control.lyapunov", "{k_psi: -1}"),
                  "parameter 'k_psi' = -1 is out of range: expected a real number in (0, inf) [rad/s]");
}

// ---------------------------------------------------------------- safety.cbf

std::vector<double> obstacles_of(const laws::ObstacleSet& set, int slots) {
  std::vector<double> v(5 * slots, 0.0);  // empty slots: r_safe = 0
  for (std::size_t i = 0; i < set.count; ++i) {
    const auto& o = set.items[i];
    const std::size_t s = 2 * i;  // every other slot is used
    v[5 * s] = o.x;
    v[5 * s + 1] = o.y;
    v[5 * s + 2] = o.vx;
    v[5 * s + 3] = o.vy;
    v[5 * s + 4] = o.r_safe;
  }
  return v;
}

// Both with the repairs (the default) and with the law of D7-D9 (stall_repair and yaw_precedence off).
TEST(SafetyCbf, PassesTheLawThroughWithEmptySlots) {
  for (const bool repaired : {true, false}) {
    const std::string switches = repaired ? "" : ", stall_repair: false, yaw_precedence: false";
    BlockHarness b("safety.cbf", "{k_cbf: 2, turn_side: right, rate_fraction: 0.3" + switches + "}",
                   {.input_widths = {{"obstacles", 30}}});
    b.initialize();
    laws::CbfParams law;
    law.k_cbf = 2;
    law.rate_fraction = 0.3;
    law.preferred_side = laws::TurnSide::right;
    law.stall_repair = repaired;
    law.yaw_precedence = repaired;
    Rng rng(13);
    int active = 0;
    for (int i = 0; i < 300; ++i) {
      laws::ObstacleSet set;
      const int n = i % 4;
      for (int j = 0; j < n; ++j) set.push({rng(-6, 6), rng(-6, 6), rng(-1, 1), rng(-1, 1), rng(0.3, 1.0)});
      const laws::Pose2 p{rng(-6, 6), rng(-6, 6), rng(-3.1, 3.1)};
      const laws::VelocityCommand u{rng(-0.5, 1.5), rng(-1, 1)};
      b.set_input("pose", {p.x, p.y, p.psi});
      b.set_input("u_c", {u.u, u.r});
      b.set_input("obstacles", obstacles_of(set, 6));
      b.step(0.0);
      const laws::CbfOutput r = laws::cbf_avoidance(p, u, set, law);
      EXPECT_EQ(b.output("u_o")[0], r.u_o.u);
      EXPECT_EQ(b.output("u_o")[1], r.u_o.r);
      EXPECT_EQ(b.output("B")[0], r.B);
      EXPECT_EQ(b.output("I")[0], r.I);
      EXPECT_EQ(b.output("J")[0], r.J);
      EXPECT_EQ(b.output("active")[0], r.active ? 1.0 : 0.0);
      EXPECT_EQ(b.output("cancelling")[0], r.cancelling ? 1.0 : 0.0);
      active += r.active;
      if (r.nearest >= 0) {
        const auto& o = set.items[r.nearest];
        EXPECT_NEAR(b.output("clearance")[0], std::hypot(p.x - o.x, p.y - o.y) - o.r_safe, 1e-9);
        EXPECT_EQ(b.output("nearest")[0], 2.0 * r.nearest);  // the input slot
      } else {
        EXPECT_EQ(b.output("nearest")[0], -1.0);
        EXPECT_TRUE(std::isinf(b.output("clearance")[0]));
      }
    }
    EXPECT_GT(active, 20);
  }
}

TEST(SafetyCbf, DeadAheadTurnsToTheChosenSideAndCanBeDisabled) {
  auto turn = [](const std::string& params) {
    BlockHarness b("safety.cbf", params, {.input_widths = {{"obstacles", 5}}});
    b.initialize();
    b.set_input("pose", {0, 0, 0});
    b.set_input("u_c", {0.7, 0});
    b.set_input("obstacles", {2.0, 0, 0, 0, 0.6});
    b.step(0.0);
    EXPECT_NEAR(b.output("clearance")[0], 1.4, 1e-12);
    return std::make_pair(b.output("u_o"), b.output("active")[0]);
  };
  const auto [left, left_active] = turn("{turn_side: left}");
  const auto [right, right_active] = turn("{turn_side: right}");
  const auto [off, off_active] = turn("{enabled: false}");
  EXPECT_EQ(left_active, 1.0);
  EXPECT_GT(left[1], 0.0);  // counter-clockwise
  EXPECT_LT(right[1], 0.0);
  EXPECT_EQ(left[1], -right[1]);
  EXPECT_LT(left[0], 0.0);  // slows the approach
  EXPECT_EQ(off[0], 0.0);
  EXPECT_EQ(off[1], 0.0);
  EXPECT_EQ(off_active, 0.0);
}

TEST(SafetyCbf, BadObstacleWidthNonFiniteSlotsAndParameterErrors) {
  BlockHarness b7("safety.cbf", "{}", {.input_widths = {{"obstacles", 7}}});
  try {
    b7.check();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_CONTAINS(e.what(), "'obstacles' is 7 wide; expected 5 per obstacle");
  }
  BlockHarness b85("safety.cbf", "{}", {.input_widths = {{"obstacles", 85}}});
  EXPECT_THROW(b85.check(), std::invalid_argument);  // 17 > 16 obstacles

  BlockHarness b("safety.cbf", "{}", {.input_widths = {{"obstacles", 10}}});
  b.check();
  b.initialize();
  b.set_input("pose", {0, 0, 0});
  b.set_input("u_c", {0.7, 0});
  b.set_input("obstacles", {kNaN, 0, 0, 0, 0.6, 3.0, 0, 0, 0, 0.6});
  b.step(0.0);
  EXPECT_NEAR(b.output("clearance")[0], 2.4, 1e-12);  // the NaN slot is ignored
  EXPECT_EQ(b.output("nearest")[0], 1.0);
  b.set_input("pose", {kNaN, 0, 0});
  b.step(0.0);  // no crash
  EXPECT_CONTAINS(error_of("safety.cbf", "{rate_fraction: 2}"),
                  "parameter 'rate_fraction' = 2 is out of range: expected a real number in [0, 1]");
  EXPECT_CONTAINS(error_of("safety.cbf", "{K: -0.1}"), "parameter 'K' = -0.1 is out of range");
  EXPECT_CONTAINS(error_of("safety.cbf", "{turn_side: up}"), "one of: left, right");
}

// ---------------------------------------------------------------- shared.joystick_map

TEST(HmiJoystickMap, PassesTheLawThroughAndClamps) {
  BlockHarness b("shared.joystick_map");
  BlockHarness raw("shared.joystick_map", "{clamp: false}");
  Rng rng(17);
  for (int i = 0; i < 100; ++i) {
    const laws::VelocityCommand u{rng(-3, 3), rng(-4, 4)};
    for (BlockHarness* h : {&b, &raw}) {
      h->set_input("u_a", {u.u, u.r});
      h->step(0.0);
    }
    const laws::MappedCommand m = laws::map_to_joystick(u, laws::JoystickMapParams{});
    EXPECT_EQ(b.output("mapped")[0], m.target.pitch);
    EXPECT_EQ(b.output("mapped")[1], m.target.roll);
    EXPECT_EQ(b.output("saturated")[0], m.saturated ? 1.0 : 0.0);
    EXPECT_DOUBLE_EQ(raw.output("mapped")[0], u.u / 1.5);
    EXPECT_DOUBLE_EQ(raw.output("mapped")[1], u.r / 2.0);
  }
  b.set_input("u_a", {0.75, -3.0});
  b.step(0.0);
  EXPECT_DOUBLE_EQ(b.output("mapped")[0], 0.5);
  EXPECT_DOUBLE_EQ(b.output("mapped")[1], -1.0);
  EXPECT_EQ(b.output("saturated")[0], 1.0);
  b.set_input("u_a", {kNaN, 0.5});
  b.step(0.0);  // no crash; NaN passes
  EXPECT_TRUE(std::isnan(b.output("mapped")[0]));
  EXPECT_DOUBLE_EQ(b.output("mapped")[1], 0.25);
  EXPECT_CONTAINS(error_of("shared.joystick_map", "{k_jx: 0}"),
                  "parameter 'k_jx' = 0 is out of range: expected a real number in (0, inf) [m/s]");
}

// ---------------------------------------------------------------- hmi.stick

TEST(HmiStick, DerivativesAreTheLawsPerAxis) {
  BlockHarness b("hmi.stick", "{stiffness_roll: 500}");
  laws::StickAxisParams pitch, roll;
  roll.stiffness = 500;
  Rng rng(19);
  for (int i = 0; i < 100; ++i) {
    const double x[4] = {rng(-1.2, 1.2), rng(-5, 5), rng(-1.2, 1.2), rng(-5, 5)};
    const double t[2] = {rng(-1, 1), rng(-1, 1)};
    const double hand[4] = {rng(0, 1), rng(-1, 1), rng(0, 1), rng(-1, 1)};
    b.continuous_state() << x[0], x[1], x[2], x[3];
    b.set_input("target", {t[0], t[1]});
    b.set_input("hand", {hand[0], hand[1], hand[2], hand[3]});
    const Eigen::VectorXd d = b.derivatives(0.0);
    const auto dp = laws::stick_axis_derivative({x[0], x[1]}, t[0], {hand[0], hand[1]}, pitch);
    const auto dr = laws::stick_axis_derivative({x[2], x[3]}, t[1], {hand[2], hand[3]}, roll);
    EXPECT_EQ(d[0], dp.q);
    EXPECT_EQ(d[1], dp.dq);
    EXPECT_EQ(d[2], dr.q);
    EXPECT_EQ(d[3], dr.dq);
    b.output_at(0.0);
    EXPECT_EQ(b.output("stick")[0], std::clamp(x[0], -1.0, 1.0));
    EXPECT_EQ(b.output("stick")[1], std::clamp(x[2], -1.0, 1.0));
  }
  EXPECT_EQ(b.declarations().inputs()[0].feedthrough, Feedthrough::None);
  EXPECT_EQ(b.declarations().inputs()[1].feedthrough, Feedthrough::None);
}

TEST(HmiStick, InitialStateNonFiniteInputsAndErrors) {
  BlockHarness b("hmi.stick", "{initial: [0.3, -0.2]}");
  b.initialize();
  b.output_at(0.0);
  EXPECT_EQ(b.output("stick")[0], 0.3);
  EXPECT_EQ(b.output("stick")[1], -0.2);
  b.set_input("target", {kNaN, 0.5});
  b.set_input("hand", {1.0, kNaN, 0.0, 0.0});
  const Eigen::VectorXd d = b.derivatives(0.0);
  const auto released_to_rest = laws::stick_axis_derivative({0.3, 0.0}, 0.0, {}, laws::StickAxisParams{});
  EXPECT_EQ(d[1], released_to_rest.dq);  // NaN target centres the stick, NaN hand lets go
  EXPECT_TRUE(std::isfinite(d[3]));
  EXPECT_CONTAINS(error_of("hmi.stick", "{stiffness_pitch: 0}"),
                  "parameter 'stiffness_pitch' = 0 is out of range: expected a real number in (0, inf) [1/s^2]");
  EXPECT_CONTAINS(error_of("hmi.stick", "{hand_stiffness: -1}"), "parameter 'hand_stiffness' = -1 is out of range");
}

// ---------------------------------------------------------------- hmi.scripted_operator

TEST(HmiScriptedOperator, TimelineWithRampsAndSingleAxisOverrides) {
  BlockHarness b("hmi.scripted_operator",
                 "{ramp: 0.5,"
                 " timeline: [{t_start: 10, t_end: 20, pitch: 0, roll: 0, grip: 1}],"
                 " roll_timeline: [{t_start: 15, t_end: 17, position: -0.6, grip: 0.8}],"
                 " pitch_timeline: [[30, 32, 0.4, 1]]}");
  auto hand = [&](double t) {
    b.output_at(t);
    return b.output("hand");
  };
  EXPECT_EQ(hand(5.0), Eigen::Vector4d::Zero());  // released
  EXPECT_DOUBLE_EQ(hand(10.25)[0], 0.5);           // ramping in
  EXPECT_EQ(hand(12.0), Eigen::Vector4d(1, 0, 1, 0));
  EXPECT_EQ(hand(16.0), Eigen::Vector4d(1, 0, 0.8, -0.6));  // roll overridden, pitch still held at rest
  EXPECT_DOUBLE_EQ(hand(19.75)[2], 0.5);                    // ramping out
  EXPECT_EQ(hand(20.0), Eigen::Vector4d::Zero());
  EXPECT_EQ(hand(31.0), Eigen::Vector4d(1, 0.4, 0, 0));  // pitch only
}

TEST(HmiScriptedOperator, RejectsBadRows) {
  EXPECT_CONTAINS(error_of("hmi.scripted_operator", "{timeline: [[5, 3, 0, 0, 1]]}"),
                  "parameter 'timeline': row 0: t_end must be later than t_start");
  EXPECT_CONTAINS(error_of("hmi.scripted_operator", "{timeline: [[0, 3, 0, 0, 1], [2, 4, 0, 0, 1]]}"),
                  "parameter 'timeline': two rows overlap");
  EXPECT_CONTAINS(error_of("hmi.scripted_operator", "{roll_timeline: [[0, 3, -2, 1]]}"),
                  "stick position must be in [-1, 1]");
  EXPECT_CONTAINS(error_of("hmi.scripted_operator", "{roll_timeline: [[0, 3, 0, 1.5]]}"), "grip must be in [0, 1]");
  EXPECT_CONTAINS(error_of("hmi.scripted_operator", "{timeline: [{t_start: 0, t_end: 3, pitch: 0, grip: 1}]}"),
                  "needs a number for 'roll'");
}

// ---------------------------------------------------------------- shared.blend

TEST(SharedBlend, PassesTheLawThroughInEveryMode) {
  Rng rng(23);
  for (const char* mode : {"stick_velocity", "stick_velocity_human_gains", "printed_error"}) {
    BlockHarness b("shared.blend", std::string("{k_s: 7, human_command: ") + mode + "}");
    laws::HumanInputParams human;
    human.k_s = 7;
    human.mode = std::string(mode) == "printed_error" ? laws::HumanInputMode::printed_error
                 : std::string(mode) == "stick_velocity" ? laws::HumanInputMode::stick_velocity
                                                         : laws::HumanInputMode::stick_velocity_human_gains;
    for (int i = 0; i < 100; ++i) {
      const laws::VelocityCommand u_a{rng(-1.5, 1.5), rng(-2, 2)};
      const laws::StickPosition target{rng(-1, 1), rng(-1, 1)}, stick{rng(-1, 1), rng(-1, 1)};
      b.set_input("u_a", {u_a.u, u_a.r});
      b.set_input("mapped", {target.pitch, target.roll});
      b.set_input("stick", {stick.pitch, stick.roll});
      b.step(0.0);
      const laws::SharedControlOutput r = laws::shared_control(u_a, target, stick, human, laws::JoystickMapParams{});
      EXPECT_EQ(b.output("u")[0], r.u.u);
      EXPECT_EQ(b.output("u")[1], r.u.r);
      EXPECT_EQ(b.output("V_h")[0], r.intent.V_hx);
      EXPECT_EQ(b.output("V_h")[1], r.intent.V_hpsi);
      EXPECT_EQ(b.output("weights")[0], r.weights.K_cx);
      EXPECT_EQ(b.output("weights")[1], r.weights.K_cpsi);
      EXPECT_EQ(b.output("u_h")[0], r.u_h.u);
      EXPECT_EQ(b.output("u_h")[1], r.u_h.r);
    }
  }
}

TEST(SharedBlend, NoHumanGivesTheAutomaticInputAndAHeldStickStops) {
  BlockHarness b("shared.blend");  // default k_s = 50 (docs/paper.md D17)
  b.set_input("u_a", {0.9, -0.4});
  b.set_input("mapped", {0.6, -0.2});
  b.set_input("stick", {0.6, -0.2});  // released stick on its target
  b.step(0.0);
  EXPECT_EQ(b.output("u")[0], 0.9);
  EXPECT_EQ(b.output("u")[1], -0.4);
  EXPECT_EQ(b.output("weights")[0], 1.0);
  // Firmly held at rest: the stick sits at 4.8 % of the target (hand 20000 against feedback 1000).
  const double held = 0.6 * 1000.0 / 21000.0;
  b.set_input("stick", {held, 0.0});
  b.step(0.0);
  EXPECT_LT(b.output("u")[0], 0.05);  // k_s = 50: u = 0.04 m/s
  EXPECT_LT(b.output("weights")[0], 0.01);
  BlockHarness table3("shared.blend", "{k_s: 5}");
  table3.set_input("u_a", {0.9, -0.4});
  table3.set_input("mapped", {0.6, -0.2});
  table3.set_input("stick", {held, 0.0});
  table3.step(0.0);
  EXPECT_GT(table3.output("u")[0], 0.4);  // Table III's k_s = 5 only slows the robot
  b.set_input("stick", {kNaN, 0.0});
  b.step(0.0);
  EXPECT_TRUE(std::isnan(b.output("u")[0]));
  EXPECT_CONTAINS(error_of("shared.blend", "{k_s: 0}"),
                  "parameter 'k_s' = 0 is out of range: expected a real number in (0, inf)");
  EXPECT_CONTAINS(error_of("shared.blend", "{human_command: joystick}"),
                  "one of: stick_velocity, stick_velocity_human_gains, printed_error");
}

}  // namespace
}  // namespace trellis
