// The last accepted sample of a source that arrives at its own times (a GNSS fix, an IMU heading): which samples
// replace it, how old it is and whether it is still fresh. Shared by the world's sensor models, which hold a measurement between epochs, and
// the controller's pose assembly, which holds what the sensors delivered.
#pragma once

#include <cmath>
#include <limits>

namespace trellis::laws {

// The last accepted sample of one source (GNSS position or IMU heading).
struct HeldSource {
  bool has = false;  // a sample was ever accepted
  double stamp = 0.0;  // [s] time of validity of the held sample
};

// Whether an incoming sample replaces the held one: it must be flagged valid, have finite values and a finite
// stamp, and not be older than the held sample (out-of-order or repeated old messages are ignored; the same
// stamp again is accepted, so a source held between its own sample hits keeps its sample).
inline bool accepts_sample(const HeldSource& held, bool valid, bool values_finite, double stamp) noexcept {
  if (!valid || !values_finite || !std::isfinite(stamp)) {
    return false;
  }
  return !held.has || stamp >= held.stamp;
}

// Age of the held sample at time t [s]: t - stamp, +inf when nothing was ever accepted.
inline double sample_age(const HeldSource& held, double t) noexcept {
  return held.has ? t - held.stamp : std::numeric_limits<double>::infinity();
}

// A sample is fresh when its age is at most its deadline. Never fresh when nothing was accepted (age +inf) or the
// age is NaN. A stamp from the future (negative age, clock skew) counts as fresh. The one freshness rule of the
// pose assembly, the stick watchdog and the deployed readers' failsafe.
inline bool is_fresh(double age, double deadline) noexcept { return age <= deadline; }

}  // namespace trellis::laws
