// The filter's 2-variable QP against a brute-force search on a fine grid of the box, on random problems.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "blocks/controller/safety/filter_qp.h"
#include "tests/safety/filter_test_util.h"

namespace trellis::laws {
namespace {

using testing::Rng;

double objective(const BoxQp& q, double u, double r) {
  return q.w_u * (u - q.u_d) * (u - q.u_d) + q.w_r * (r - q.r_d) * (r - q.r_d);
}

bool satisfies(const HalfPlaneSet<8>& planes, double u, double r, double tol) {
  for (std::size_t i = 0; i < planes.count; ++i) {
    const HalfPlane& h = planes.items[i];
    if (h.a_u * u + h.a_r * r < h.bound - tol * (1 + std::hypot(h.a_u, h.a_r))) return false;
  }
  return true;
}

TEST(FilterQp, MatchesABruteForceGridSearch) {
  Rng rng(21);
  int feasible = 0, infeasible = 0, constrained = 0;
  for (int n = 0; n < 400; ++n) {
    BoxQp q;
    q.u_lo = rng.uniform(-1, 0.5);
    q.u_hi = q.u_lo + rng.uniform(0.01, 1.5);
    q.r_lo = rng.uniform(-2, 1);
    q.r_hi = q.r_lo + rng.uniform(0.01, 3);
    q.u_d = rng.uniform(-2, 2);
    q.r_d = rng.uniform(-3, 3);
    q.w_u = rng.uniform(0.05, 5);
    q.w_r = rng.uniform(0.05, 5);
    HalfPlaneSet<8> planes;
    const int m = rng.integer(0, 8);
    for (int i = 0; i < m; ++i) {
      // A line through a random point of (or near) the box, with a random normal.
      const double px = rng.uniform(q.u_lo - 0.2, q.u_hi + 0.2), py = rng.uniform(q.r_lo - 0.2, q.r_hi + 0.2);
      const double ang = rng.uniform(-M_PI, M_PI), s = rng.uniform(0.1, 10);
      planes.push({s * std::cos(ang), s * std::sin(ang), s * (std::cos(ang) * px + std::sin(ang) * py)});
    }
    const QpSolution sol = solve_box_qp(q, planes);
    // Brute force: the best grid point of the box that satisfies every half-plane.
    const int N = 300;
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= N; ++i) {
      for (int j = 0; j <= N; ++j) {
        const double u = q.u_lo + (q.u_hi - q.u_lo) * i / N, r = q.r_lo + (q.r_hi - q.r_lo) * j / N;
        if (satisfies(planes, u, r, 0.0)) best = std::min(best, objective(q, u, r));
      }
    }
    if (!sol.feasible) {
      EXPECT_EQ(best, std::numeric_limits<double>::infinity()) << "case " << n << ": a grid point is feasible";
      ++infeasible;
      continue;
    }
    ++feasible;
    EXPECT_GE(sol.u, q.u_lo - 1e-9);
    EXPECT_LE(sol.u, q.u_hi + 1e-9);
    EXPECT_GE(sol.r, q.r_lo - 1e-9);
    EXPECT_LE(sol.r, q.r_hi + 1e-9);
    EXPECT_TRUE(satisfies(planes, sol.u, sol.r, 1e-9)) << "case " << n;
    const double f = objective(q, sol.u, sol.r);
    EXPECT_LE(f, best + 1e-9) << "case " << n << ": the grid found a better point";
    if (m > 0 && f > objective(q, std::clamp(q.u_d, q.u_lo, q.u_hi), std::clamp(q.r_d, q.r_lo, q.r_hi)) + 1e-9)
      ++constrained;
  }
  // The random problems exercise every branch: feasible, infeasible, and optima moved by the half-planes.
  EXPECT_GT(feasible, 100);
  EXPECT_GT(infeasible, 20);
  EXPECT_GT(constrained, 50);
}

TEST(FilterQp, WithoutHalfPlanesTheOptimumIsTheClampedTarget) {
  const BoxQp q{-1, 1, -2, 2, 3, -0.5, 1, 1};
  const QpSolution s = solve_box_qp(q, nullptr, 0);
  ASSERT_TRUE(s.feasible);
  EXPECT_EQ(s.u, 1.0);
  EXPECT_EQ(s.r, -0.5);
}

TEST(FilterQp, AVertexOfTwoHalfPlanes) {
  // u <= 0.5 and r >= u, target (1, -1), unit weights: the projection of the target onto r = u, (0, 0), satisfies
  // u <= 0.5, so it is the optimum (one line tight).
  HalfPlaneSet<8> planes;
  planes.push({-1, 0, -0.5});
  planes.push({-1, 1, 0});
  const QpSolution s = solve_box_qp({-1, 1, -2, 2, 1, -1, 1, 1}, planes);
  ASSERT_TRUE(s.feasible);
  EXPECT_NEAR(s.u, 0.0, 1e-12);
  EXPECT_NEAR(s.r, 0.0, 1e-12);
  // With u >= 0.5 instead the two lines meet at (0.5, 0.5), the optimum.
  planes.items[0] = {1, 0, 0.5};
  const QpSolution v = solve_box_qp({-1, 1, -2, 2, 1, -1, 1, 1}, planes);
  ASSERT_TRUE(v.feasible);
  EXPECT_NEAR(v.u, 0.5, 1e-12);
  EXPECT_NEAR(v.r, 0.5, 1e-12);
}

}  // namespace
}  // namespace trellis::laws
