#include "blocks/world/disturbance/disturbance.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "blocks/world/sensors/noise.h"

namespace trellis::laws {

const ParamTable<DisturbanceParams>& DisturbanceParams::param_table() {
  static const ParamTable<DisturbanceParams> table{
      real_field(&DisturbanceParams::C_d, "C_d", "(m/s)^2 + (rad/s)^2", Interval::closed(0, 100),
                 "bound of ||d||^2, Eq. (10)"),
      real_field(&DisturbanceParams::surge_share, "surge_share", "", Interval::closed(0, 1),
                 "share of C_d in the surge channel d_x (the rest in d_psi)"),
      integer_field(&DisturbanceParams::components, "components", Interval::closed(1, 1000), "sines per channel (M)"),
      real_field(&DisturbanceParams::min_frequency, "min_frequency", "Hz", Interval::above(0),
                 "lowest frequency of the sines"),
      real_field(&DisturbanceParams::max_frequency, "max_frequency", "Hz", Interval::above(0),
                 "highest frequency of the sines (the bandwidth)"),
  };
  return table;
}

ParamErrors DisturbanceParams::validate() const {
  ParamErrors errors;
  if (!(max_frequency >= min_frequency)) {
    errors.emplace_back("max_frequency", "max_frequency = " + with_unit(max_frequency, "Hz") +
                                             " must be at least min_frequency = " + with_unit(min_frequency, "Hz"));
  }
  return errors;
}

BoundedDisturbance::BoundedDisturbance(const DisturbanceParams& params, std::uint64_t seed) {
  amplitude_ = {std::sqrt(params.surge_share * params.C_d), std::sqrt((1.0 - params.surge_share) * params.C_d)};
  const auto m = static_cast<std::size_t>(params.components);
  const double log_ratio = std::log(params.max_frequency / params.min_frequency);
  for (int c = 0; c < 2; ++c) {
    SplitMix64 rng(seed, static_cast<std::uint64_t>(c));
    frequency_[c].resize(m);
    phase_[c].resize(m);
    for (std::size_t k = 0; k < m; ++k) {
      frequency_[c][k] = params.min_frequency * std::exp(log_ratio * rng.uniform01());
      phase_[c][k] = 2.0 * std::numbers::pi * rng.uniform01();
    }
  }
}

std::array<double, 2> BoundedDisturbance::at(double t) const noexcept {
  std::array<double, 2> d{0.0, 0.0};
  if (!std::isfinite(t)) return d;
  for (int c = 0; c < 2; ++c) {
    const std::vector<double>& f = frequency_[c];
    double sum = 0.0;
    for (std::size_t k = 0; k < f.size(); ++k) sum += std::sin(2.0 * std::numbers::pi * f[k] * t + phase_[c][k]);
    const double a = amplitude_[c];
    d[c] = std::clamp(a * sum / static_cast<double>(f.size()), -a, a);
  }
  return d;
}

}  // namespace trellis::laws
