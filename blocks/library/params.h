// Parameter range tables that the laws publish and the runtime block wrappers reuse.
//
// Each parameter struct of a law has a constexpr table of FieldSpec rows (name, unit, member, valid range, doc)
// and a validate() member that returns every violated field with its valid range, so that a graph loader can
// report "field and valid range" errors before anything runs. Validation runs at load time only, so it may
// allocate; the laws themselves never do.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace trellis::laws {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// A real interval with open or closed ends; NaN is never contained. Same fields and meaning as the runtime's
// trellis::Interval (runtime/param.h), so a block wrapper converts it field by field: {lo, hi, lo_open, hi_open}.
struct Interval {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = false;
  bool hi_open = false;

  static constexpr Interval open(double lo, double hi) { return {lo, hi, true, true}; }
  static constexpr Interval closed(double lo, double hi) { return {lo, hi, false, false}; }
  static constexpr Interval positive() { return {0.0, kInf, true, true}; }      // (0, inf)
  static constexpr Interval non_negative() { return {0.0, kInf, false, true}; } // [0, inf)
  static constexpr Interval at_least(double lo) { return {lo, kInf, false, true}; }

  constexpr bool contains(double v) const {
    const bool above = lo_open ? v > lo : v >= lo;
    const bool below = hi_open ? v < hi : v <= hi;
    return above && below;  // false for NaN
  }
  // "(0, inf)", "[1, 10]", ...
  std::string describe() const;
};

template <class P>
struct FieldSpec {
  const char* name;
  const char* unit;  // "" for dimensionless
  double P::*member;
  Interval range;
  const char* doc;
};

// One violated parameter: the field name and a message "k_x = -1 [1/s] is outside the valid range (0, inf)".
struct ParamError {
  std::string field;
  std::string message;
};
using ParamErrors = std::vector<ParamError>;

std::string describe_value(double value, const char* unit);

template <class P, std::size_t N>
void check_fields(const P& params, const std::array<FieldSpec<P>, N>& specs, ParamErrors& out) {
  for (const auto& spec : specs) {
    const double v = params.*(spec.member);
    if (!spec.range.contains(v)) {
      out.push_back({spec.name, std::string(spec.name) + " = " + describe_value(v, spec.unit) +
                                    " is outside the valid range " + spec.range.describe()});
    }
  }
}

}  // namespace trellis::laws
