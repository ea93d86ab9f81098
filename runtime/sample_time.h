#pragma once
// When a block computes: continuously (every integrator evaluation), periodically (period and offset, exact
// rationals), inherited from what drives it, or once (constant). Simulink's sample-time notion.

#include <string>

#include "runtime/rational.h"

namespace trellis {

struct SampleTime {
  enum class Kind { Continuous, Periodic, Inherited, Constant };

  Kind kind = Kind::Inherited;
  Rational period{0, 1};  // Periodic only, > 0
  Rational offset{0, 1};  // Periodic only, 0 <= offset < period

  static SampleTime continuous() { return {Kind::Continuous, {0, 1}, {0, 1}}; }
  static SampleTime inherited() { return {Kind::Inherited, {0, 1}, {0, 1}}; }
  static SampleTime constant() { return {Kind::Constant, {0, 1}, {0, 1}}; }
  static SampleTime periodic(Rational period, Rational offset = {0, 1}) { return {Kind::Periodic, period, offset}; }

  bool is_periodic() const { return kind == Kind::Periodic; }
  std::string str() const;  // "continuous", "inherited", "constant", "0.01 s", "0.1 s offset 0.05 s"

  friend bool operator==(const SampleTime&, const SampleTime&) = default;
};

}  // namespace trellis
