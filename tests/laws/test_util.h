// Helpers shared by the law tests: deterministic random numbers and a unicycle integrator.
#pragma once

#include <cmath>
#include <random>

#include "blocks/library/types.h"

namespace trellis::laws::testing {

// Fixed-seed generator; every test builds its own so test order does not matter.
class Rng {
 public:
  explicit Rng(unsigned seed) : gen_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }

 private:
  std::mt19937_64 gen_;
};

// Eq. (1)-(2): x_dot = u cos psi, y_dot = u sin psi, psi_dot = r. Heading kept unwrapped.
inline Pose2 unicycle_rate(const Pose2& p, const VelocityCommand& u) {
  return Pose2{u.u * std::cos(p.psi), u.u * std::sin(p.psi), u.r};
}

// One RK4 step of the unicycle under a constant command.
inline Pose2 unicycle_step(const Pose2& p, const VelocityCommand& u, double dt) {
  auto add = [](const Pose2& a, const Pose2& b, double k) { return Pose2{a.x + k * b.x, a.y + k * b.y, a.psi + k * b.psi}; };
  const Pose2 k1 = unicycle_rate(p, u);
  const Pose2 k2 = unicycle_rate(add(p, k1, 0.5 * dt), u);
  const Pose2 k3 = unicycle_rate(add(p, k2, 0.5 * dt), u);
  const Pose2 k4 = unicycle_rate(add(p, k3, dt), u);
  return Pose2{p.x + dt / 6.0 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x), p.y + dt / 6.0 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y),
               p.psi + dt / 6.0 * (k1.psi + 2 * k2.psi + 2 * k3.psi + k4.psi)};
}

// One RK4 step of the continuous closed loop: a reference unicycle driven by `ref_cmd` and the robot driven by
// law(desired, robot), re-evaluated at every stage (no zero-order hold).
template <class Law>
void closed_loop_step(Pose2& desired, Pose2& robot, const VelocityCommand& ref_cmd, const Law& law, double dt) {
  auto add = [](const Pose2& a, const Pose2& b, double k) { return Pose2{a.x + k * b.x, a.y + k * b.y, a.psi + k * b.psi}; };
  auto f = [&](const Pose2& d, const Pose2& r, Pose2& dd, Pose2& dr) {
    dd = unicycle_rate(d, ref_cmd);
    dr = unicycle_rate(r, law(d, r));
  };
  Pose2 d1, r1, d2, r2, d3, r3, d4, r4;
  f(desired, robot, d1, r1);
  f(add(desired, d1, 0.5 * dt), add(robot, r1, 0.5 * dt), d2, r2);
  f(add(desired, d2, 0.5 * dt), add(robot, r2, 0.5 * dt), d3, r3);
  f(add(desired, d3, dt), add(robot, r3, dt), d4, r4);
  auto combine = [dt](const Pose2& p, const Pose2& a, const Pose2& b, const Pose2& c, const Pose2& d) {
    return Pose2{p.x + dt / 6.0 * (a.x + 2 * b.x + 2 * c.x + d.x), p.y + dt / 6.0 * (a.y + 2 * b.y + 2 * c.y + d.y),
                 p.psi + dt / 6.0 * (a.psi + 2 * b.psi + 2 * c.psi + d.psi)};
  };
  desired = combine(desired, d1, d2, d3, d4);
  robot = combine(robot, r1, r2, r3, r4);
}

}  // namespace trellis::laws::testing
