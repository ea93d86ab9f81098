#include "runtime/sample_time.h"

#include <cstdio>

namespace trellis {
namespace {

std::string seconds(Rational r) {
  char text[64];
  std::snprintf(text, sizeof text, "%.12g", r.to_double());
  return text;
}

}  // namespace

std::string SampleTime::str() const {
  switch (kind) {
    case Kind::Continuous: return "continuous";
    case Kind::Inherited: return "inherited";
    case Kind::Constant: return "constant";
    case Kind::Periodic:
      if (offset.is_zero()) return seconds(period) + " s";
      return seconds(period) + " s offset " + seconds(offset) + " s";
  }
  return "?";
}

}  // namespace trellis
