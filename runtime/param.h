#pragma once
// Typed block parameters: each has a kind, a unit, a default (or is required), a valid range and a doc string.
// This is the only parameter declaration of the project: blocks declare their parameters with it in their registry
// entry, and the paper's laws declare the fields of their parameter structs with it (runtime/param_table.h). The
// loader checks every value from YAML or the command line against the declaration before any block is built, and
// blocks read the checked values by name while they are configured (never in the stepping loop).
//
// Declarations and checked values only: this header and param.cpp form the small library trellis_params, which
// the laws link without the rest of the runtime (no scheduler, no YAML).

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

enum class ParamKind { Real, Integer, Boolean, Text, Choice, Vector, Matrix, Path, Table };
const char* to_string(ParamKind kind);

// A numeric interval, possibly open or unbounded at either end. Values are finite wherever a parameter is
// checked, so an infinite end means "no bound".
struct Interval {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static constexpr Interval any() { return {}; }
  static constexpr Interval closed(double lo, double hi) { return {lo, hi, false, false}; }
  static constexpr Interval above(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }
  static constexpr Interval at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
  static constexpr Interval at_most(double hi) { return {-std::numeric_limits<double>::infinity(), hi, false, false}; }

  // False for NaN.
  constexpr bool contains(double v) const {
    const bool above_lo = lo_open ? v > lo : v >= lo;
    const bool below_hi = hi_open ? v < hi : v <= hi;
    return above_lo && below_hi;
  }
  bool unbounded() const;
  std::string str() const;  // "(0, inf)", "[0, 1]", "any finite value"
};

// One entry of a table row: a number (Real and Integer fields) or a text (Text and Choice fields).
using TableCell = std::variant<double, std::string>;

// A table parameter: rows of named fields of their own kinds, e.g. an operator's intents
// {do: pass, obstacle: Obs2, side: right, margin: 0.1}. Every row has every field (the declaration's defaults
// fill the ones a row leaves out), in the declaration's order.
struct TableRows {
  std::vector<std::string> fields;
  std::vector<std::vector<TableCell>> rows;

  // The field's column, or -1.
  int column(std::string_view field) const;
  double number(std::size_t row, std::string_view field) const;       // @pre a Real or Integer field
  const std::string& text(std::size_t row, std::string_view field) const;  // @pre a Text or Choice field
  bool operator==(const TableRows&) const = default;
};

// A matrix parameter is row-major in YAML (a list of rows); Eigen's default storage does not matter to users.
using ParamValue =
    std::variant<double, std::int64_t, bool, std::string, std::vector<double>, Eigen::MatrixXd, TableRows>;

// A value as YAML flow text, for `trellis blocks` and messages: 0.08, true, left, "" (empty text), [0, 0],
// [[0, 1], [2, 3]]. Lists of more than 8 numbers are shortened with their size: [10, 0, 0, ...] (12 values).
std::string flow_text(const ParamValue& value);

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
  std::vector<ParamSpec> fields;            // Table: each field's own declaration (Real, Integer, Text, Choice);
                                            // a field without a default must be given in every row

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

  // Real and Integer (and each element of Vector and Matrix): whether `v` is a value this parameter accepts
  // (finite, in range, and whole for an Integer), and the message that says it is not. Every range check of a
  // number goes through these two, so a value from YAML and a field of a law's struct set in C++ get the same
  // words: "parameter 'k_x' = -1 is out of range: expected a real number in (0, inf) [1/s]".
  bool admits(double v) const;
  std::string out_of_range(double v) const;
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
// Rows of named fields, each declared by its own spec (units, ranges and choices per field). The default is no
// rows. @throws std::invalid_argument for a field of another kind, or two fields of one name.
ParamSpec table(std::string name, std::vector<ParamSpec> fields, std::string doc);
}  // namespace param

// A parameter that is not right: thrown by a block while it is configured, for checks that involve several
// parameters or external files, and returned by check_params() (runtime/param_table.h) for a law's struct. The
// loader reports it at the location where `param` was written (or at the block, when empty).
class ParamError : public std::runtime_error {
 public:
  ParamError(std::string param, const std::string& message) : std::runtime_error(message), param_(std::move(param)) {}
  const std::string& param() const { return param_; }

 private:
  std::string param_;
};
using ParamErrors = std::vector<ParamError>;

// "3 [m]" (or "3" without a unit): a number as the parameter messages show it.
std::string with_unit(double value, const std::string& unit);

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
  const TableRows& table(std::string_view name) const;

  const std::vector<ParamSpec>& specs() const { return *specs_; }
  const std::vector<ParamValue>& values() const { return values_; }

 private:
  const ParamValue& find(std::string_view name, ParamKind expected) const;

  const std::vector<ParamSpec>* specs_ = nullptr;
  std::vector<ParamValue> values_;
};

}  // namespace trellis
