#include "blocks/world/disturbance/disturbance.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "blocks/world/sensors/noise.h"

namespace trellis::laws {

ParamErrors DisturbanceParams::validate() const {
  ParamErrors errors;
  auto bad = [&](const char* field, double v, const char* unit, const char* range) {
    errors.push_back({field, std::string(field) + " = " + describe_value(v, unit) + " is outside the valid range " + range});
  };
  if (!(C_d >= 0.0 && std::isfinite(C_d))) bad("C_d", C_d, "", "[0, inf)");
  if (!(surge_share >= 0.0 && surge_share <= 1.0)) bad("surge_share", surge_share, "", "[0, 1]");
  if (!(components >= 1.0 && components <= 1000.0 && components == std::floor(components)))
    bad("components", components, "", "whole numbers in [1, 1000]");
  if (!(min_frequency > 0.0 && std::isfinite(min_frequency))) bad("min_frequency", min_frequency, "Hz", "(0, inf)");
  if (!(max_frequency >= min_frequency && std::isfinite(max_frequency)))
    errors.push_back({"max_frequency", "max_frequency = " + describe_value(max_frequency, "Hz") +
                                           " must be at least min_frequency = " + describe_value(min_frequency, "Hz")});
  return errors;
}

BoundedDisturbance::BoundedDisturbance(const DisturbanceParams& params, std::uint64_t seed) {
  const ParamErrors errors = params.validate();
  if (!errors.empty()) throw std::invalid_argument(errors.front().message);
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
