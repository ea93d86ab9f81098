#include "io/plot/ticks.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace trellis::plot {
namespace {

constexpr double kIndexTolerance = 1e-9;  // absorbs rounding in value/step so that 0.3/0.1 counts as 3

// m * 10^e, computed so that decimal steps are as exact as doubles allow: 10^e is exact up to 1e22, and dividing
// an integer by it (for negative e) rounds once, where multiplying by 0.001 would round twice.
double scaled(double integer, int exponent) {
  if (exponent >= 0) return integer * std::pow(10.0, exponent);
  if (exponent >= -300) return integer / std::pow(10.0, -exponent);
  return integer * std::pow(10.0, exponent);
}

std::string replace_minus_signs(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '-') {
      out += "\u2212";
    } else {
      out += c;
    }
  }
  return out;
}

std::string fixed_label(double value, int decimals) {
  std::array<char, 400> buffer{};
  const auto result =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, std::chars_format::fixed, decimals);
  return replace_minus_signs(std::string(buffer.data(), result.ptr));
}

// "1.50e+06" from to_chars becomes "1.50e6"; "2e-05" becomes "2e−5".
std::string scientific_label(double value, int step_exponent) {
  if (value == 0) return "0";
  const int value_exponent = static_cast<int>(std::floor(std::log10(std::abs(value))));
  const int decimals = std::clamp(value_exponent - step_exponent, 0, 16);
  std::array<char, 64> buffer{};
  const auto result =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), value, std::chars_format::scientific, decimals);
  std::string text(buffer.data(), result.ptr);
  const std::size_t e = text.find('e');
  std::string mantissa = text.substr(0, e);
  std::string exponent = text.substr(e + 1);
  const bool negative = exponent.front() == '-';
  exponent.erase(0, 1);
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return replace_minus_signs(mantissa + "e" + (negative ? "-" : "") + exponent);
}

}  // namespace

Ticks nice_ticks(double low, double high, int max_ticks) {
  if (!std::isfinite(low) || !std::isfinite(high) || !(high > low)) return {};
  max_ticks = std::max(max_ticks, 3);  // two ticks cannot cover a range that straddles a multiple of the step
  // Halves keep the span finite even for limits near +-DBL_MAX.
  const double half_span = high / 2 - low / 2;
  const int base_exponent =
      static_cast<int>(std::floor(std::log10(half_span) + std::log10(2.0 / (max_ticks - 1))));
  // The smallest step that can cover the range lies in the decade of span / (max_ticks - 1) or the next one.
  for (int exponent = base_exponent - 1; exponent <= base_exponent + 2; ++exponent) {
    for (int mantissa : {1, 2, 5}) {
      const double step = scaled(mantissa, exponent);
      if (!std::isfinite(step)) continue;
      const double first = std::floor(low / step + kIndexTolerance);
      const double last = std::ceil(high / step - kIndexTolerance);
      if (!std::isfinite(first) || !std::isfinite(last) || last - first + 1 > max_ticks) continue;
      Ticks ticks{step, mantissa, exponent, {}};
      for (double index = first; index <= last; ++index) {
        ticks.values.push_back(scaled(index * mantissa, exponent) + 0.0);  // + 0.0 turns -0 into 0
      }
      // Near +-DBL_MAX the covering ticks themselves may not exist as doubles.
      if (!std::isfinite(ticks.values.front()) || !std::isfinite(ticks.values.back())) continue;
      return ticks;
    }
  }
  return {};
}

Ticks ticks_within(const Ticks& ticks, double low, double high) {
  Ticks inside = ticks;
  inside.values.clear();
  const double tolerance = ticks.step * kIndexTolerance;
  for (double value : ticks.values) {
    if (value >= low - tolerance && value <= high + tolerance) inside.values.push_back(value);
  }
  return inside;
}

std::vector<std::string> tick_labels(const Ticks& ticks) {
  double largest = 0;
  for (double value : ticks.values) largest = std::max(largest, std::abs(value));
  const bool scientific = largest >= 1e6 || ticks.exponent < -4;
  std::vector<std::string> labels;
  for (double value : ticks.values) {
    labels.push_back(scientific ? scientific_label(value, ticks.exponent)
                                : fixed_label(value, std::max(0, -ticks.exponent)));
  }
  return labels;
}

}  // namespace trellis::plot
