#include "blocks/library/params.h"

#include <cmath>
#include <sstream>

namespace trellis::laws {

namespace {
std::string number(double v) {
  if (std::isinf(v)) {
    return v > 0 ? "inf" : "-inf";
  }
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}
}  // namespace

std::string Interval::describe() const {
  const bool lo_bracket = !lo_open && !std::isinf(lo);
  const bool hi_bracket = !hi_open && !std::isinf(hi);
  return std::string(lo_bracket ? "[" : "(") + number(lo) + ", " + number(hi) + (hi_bracket ? "]" : ")");
}

std::string describe_value(double value, const char* unit) {
  std::string s = number(value);
  if (unit != nullptr && unit[0] != '\0') {
    s += std::string(" [") + unit + "]";
  }
  return s;
}

}  // namespace trellis::laws
