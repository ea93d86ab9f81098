// A bounded, smooth, seeded matched disturbance d = [d_x, d_psi] for the plant (9), satisfying Assumption 1:
// continuous and bounded with ||d||^2 = d_x^2 + d_psi^2 <= C_d (10).
//
// Model: per channel a sum of M sines with seeded frequencies and phases and equal amplitudes A_i / M,
//
//     d_i(t) = (A_i / M) sum_k sin(2 pi f_ik t + phi_ik),   A_x = sqrt(s C_d),  A_psi = sqrt((1 - s) C_d),
//
// with s = surge_share. Then |d_i| <= A_i for every t, so ||d||^2 <= A_x^2 + A_psi^2 = C_d (the value is also
// clamped to [-A_i, A_i] so that rounding can never exceed it). d is C-infinity, |d_i'| <= 2 pi f_max A_i, and its
// spectrum lies in [f_min, f_max]. The frequencies are log-uniform in [f_min, f_max] and the phases uniform in
// [0, 2 pi), drawn once from the seed with SplitMix64 (blocks/world/sensors/noise.h), so the same seed gives the same
// d(t) on every platform. With random phases d_i is close to Gaussian for large M, with RMS A_i / sqrt(2 M):
// the bound is rigorous but rarely approached (M = 1 reaches it; M = 4 has RMS 0.35 A_i).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "runtime/param_table.h"

namespace trellis::laws {

struct DisturbanceParams {
  double C_d = 0.1;            // bound of ||d||^2 (10) [mixed: (m/s)^2 + (rad/s)^2], Sec. VI-B4 suggests ~0.1
  double surge_share = 0.5;    // share s of C_d in the surge channel
  double components = 4;       // M, sines per channel, a whole number
  double min_frequency = 0.02; // f_min [Hz]
  double max_frequency = 0.5;  // f_max [Hz], >= f_min: the bandwidth

  static const ParamTable<DisturbanceParams>& param_table();  // every field's declaration (runtime/param_table.h)
  ParamErrors validate() const;  // max_frequency >= min_frequency
};

class BoundedDisturbance {
 public:
  // @pre check_params(params) is empty: the loader checks a graph's values, code that sets them by hand checks
  // them.
  BoundedDisturbance(const DisturbanceParams& params, std::uint64_t seed);

  // d(t) = [d_x (m/s), d_psi (rad/s)]. Non-finite t gives [0, 0].
  std::array<double, 2> at(double t) const noexcept;
  // A_i: the bound of |d_i| (channel 0: surge, 1: yaw).
  double amplitude(int channel) const noexcept { return amplitude_[channel]; }
  // The drawn frequencies [Hz] and phases [rad] of a channel (for tests and the docs).
  const std::vector<double>& frequencies(int channel) const noexcept { return frequency_[channel]; }
  const std::vector<double>& phases(int channel) const noexcept { return phase_[channel]; }

 private:
  std::array<double, 2> amplitude_{};
  std::array<std::vector<double>, 2> frequency_, phase_;
};

}  // namespace trellis::laws
