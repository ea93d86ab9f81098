#pragma once
// The percentile rule of the timing figures in metrics.json (tick times, the real-time executor's latency and
// jitter, the NMPC's solve times): the value of nearest rank round(p (n - 1)) in sorted order, no interpolation.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace trellis {

// The p-percentile (p in [0, 1]) of `values`, which it reorders (std::nth_element); 0 when there are none.
template <class T>
double percentile(std::vector<T>& values, double p) {
  if (values.empty()) return 0.0;
  const std::size_t rank = std::min(values.size() - 1, static_cast<std::size_t>(p * (values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank), values.end());
  return static_cast<double>(values[rank]);
}

}  // namespace trellis
