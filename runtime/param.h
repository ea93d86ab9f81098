#pragma once
// Typed block parameters: each has a kind, a unit, a default (or is required), a valid range and a doc string.
// Blocks declare them in their registry entry; the loader checks every value from YAML or the command line
// against the declaration before any block is built, and blocks read the checked values by name while they are
// configured (never in the stepping loop).

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace trellis {

enum class ParamKind { Real, Integer, Boolean, Text, Choice, Vector, Matrix, Path };
const char* to_string(ParamKind kind);

// A numeric interval, possibly open or unbounded at either end.
struct Interval {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Interval any() { return {}; }
  static Interval closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Interval above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }
  static Interval at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  static Interval at_most(double hi) { return {-std::numeric_limits<double>::infinity(), hi, false, false}; }

  bool contains(double v) const;
  bool unbounded() const;
  std::string str() const;  // "(0, inf)", "[0, 1]", "any real"
};

// A matrix parameter is row-major in YAML (a list of rows); Eigen's default storage does not matter to users.
using ParamValue = std::variant<double, std::int64_t, bool, std::string, std::vector<double>, Eigen::MatrixXd>;

struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::Real;
  std::string unit;  // SI, "" for dimensionless
  std::string doc;
  std::optional<ParamValue> default_value;  // none: the parameter is required
  Interval range;                           // Real, Integer, and every element of Vector and Matrix
  int length = -1;                          // Vector: exact length; Matrix: exact rows (-1: any)
  int min_length = 0;                       // Vector and Matrix: at least this many elements / rows
  int cols = -1;                            // Matrix: exact columns (-1: any, but all rows equal)
  std::vector<std::string> choices;         // Choice
  std::vector<std::string> columns;         // Matrix: column names, so YAML may give rows as maps

  // Fluent refinements, e.g. param::real("k_x", 0.6, "1/s", "surge gain").in(Interval::above(0)).
  ParamSpec& in(Interval r) { range = r; return *this; }
  ParamSpec& size(int n) { length = n; return *this; }
  ParamSpec& at_least_size(int n) { min_length = n; return *this; }
  ParamSpec& columns_named(std::vector<std::string> names) {
    cols = static_cast<int>(names.size());
    columns = std::move(names);
    return *this;
  }
  ParamSpec& required() { default_value.reset(); return *this; }

  bool is_required() const { return !default_value.has_value(); }
  std::string describe_expected() const;  // "a real number in (0, inf) [1/s]", "one of: left, right", ...
};

namespace param {
ParamSpec real(std::string name, double fallback, std::string unit, std::string doc);
ParamSpec integer(std::string name, std::int64_t fallback, std::string doc);
ParamSpec boolean(std::string name, bool fallback, std::string doc);
ParamSpec text(std::string name, std::string fallback, std::string doc);
ParamSpec choice(std::string name, std::string fallback, std::vector<std::string> choices, std::string doc);
ParamSpec vector(std::string name, std::vector<double> fallback, std::string unit, std::string doc);
ParamSpec matrix(std::string name, Eigen::MatrixXd fallback, std::string unit, std::string doc);
// A file path; relative paths are resolved against the YAML file that wrote them. Empty means "none".
ParamSpec path(std::string name, std::string fallback, std::string doc);
}  // namespace param

// Thrown by a block while it is configured, for checks that involve several parameters or external files.
// The loader reports it at the location where `param` was written (or at the block, when empty).
class ParamError : public std::runtime_error {
 public:
  ParamError(std::string param, const std::string& message) : std::runtime_error(message), param_(std::move(param)) {}
  const std::string& param() const { return param_; }

 private:
  std::string param_;
};

// The checked values of one block's parameters, defaults filled in.
class Params {
 public:
  Params() = default;
  Params(const std::vector<ParamSpec>* specs, std::vector<ParamValue> values);

  double real(std::string_view name) const;
  std::int64_t integer(std::string_view name) const;
  bool boolean(std::string_view name) const;
  const std::string& text(std::string_view name) const;  // Text, Choice and Path (Path: absolute, or "")
  const std::vector<double>& vector(std::string_view name) const;
  const Eigen::MatrixXd& matrix(std::string_view name) const;

  const std::vector<ParamSpec>& specs() const { return *specs_; }
  const std::vector<ParamValue>& values() const { return values_; }

 private:
  const ParamValue& find(std::string_view name, ParamKind expected) const;

  const std::vector<ParamSpec>* specs_ = nullptr;
  std::vector<ParamValue> values_;
};

}  // namespace trellis
