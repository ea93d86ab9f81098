#pragma once
// Axis ticks at "nice" values (1, 2 or 5 times a power of ten) and their labels.

#include <string>
#include <vector>

namespace trellis::plot {

struct Ticks {
  double step = 0;   // mantissa * 10^exponent
  int mantissa = 1;  // 1, 2 or 5
  int exponent = 0;
  std::vector<double> values;  // ascending, exact multiples of step (computed from integers, never accumulated)
};

// The nice ticks that cover [low, high]: the first is <= low, the last >= high, there are at most max_ticks
// (raised to 3 if smaller) of them, and the step is the smallest nice step that allows this.
// Example: 0..9.7 with at most 6 ticks gives 0, 2, 4, 6, 8, 10. Non-finite or empty ranges give no ticks.
Ticks nice_ticks(double low, double high, int max_ticks);

// Only the ticks of `ticks` inside [low, high] (with a tolerance of a billionth of a step).
Ticks ticks_within(const Ticks& ticks, double low, double high);

// Labels with the same number of decimals for the whole axis, chosen from the step ("0.0", "0.5", "1.0"), and
// a Unicode minus sign. Values of a million and above, or steps below 1e-4, are written as "2.5e6" or "−3e−5".
std::vector<std::string> tick_labels(const Ticks& ticks);

}  // namespace trellis::plot
