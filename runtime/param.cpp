#include "runtime/param.h"

#include <cmath>
#include <cstdio>

namespace trellis {
namespace {

std::string number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

bool string_kind(ParamKind k) { return k == ParamKind::Text || k == ParamKind::Choice || k == ParamKind::Path; }

}  // namespace

const char* to_string(ParamKind kind) {
  switch (kind) {
    case ParamKind::Real: return "real";
    case ParamKind::Integer: return "integer";
    case ParamKind::Boolean: return "boolean";
    case ParamKind::Text: return "text";
    case ParamKind::Choice: return "choice";
    case ParamKind::Vector: return "vector";
    case ParamKind::Matrix: return "matrix";
    case ParamKind::Path: return "path";
  }
  return "?";
}

bool Interval::contains(double v) const {
  if (std::isnan(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

bool Interval::unbounded() const { return std::isinf(lo) && lo < 0 && std::isinf(hi) && hi > 0; }

std::string Interval::str() const {
  if (unbounded()) return "any finite value";
  return std::string(lo_open || std::isinf(lo) ? "(" : "[") + number(lo) + ", " + number(hi) +
         (hi_open || std::isinf(hi) ? ")" : "]");
}

std::string ParamSpec::describe_expected() const {
  std::string unit_text = unit.empty() ? "" : " [" + unit + "]";
  std::string range_text = range.unbounded() ? "" : " in " + range.str();
  switch (kind) {
    case ParamKind::Real: return "a real number" + range_text + unit_text;
    case ParamKind::Integer: return "an integer" + range_text;
    case ParamKind::Boolean: return "true or false";
    case ParamKind::Text: return "a string";
    case ParamKind::Path: return "a file path (relative to the YAML file)";
    case ParamKind::Choice: {
      std::string text = "one of:";
      for (std::size_t i = 0; i < choices.size(); ++i) text += (i ? ", " : " ") + choices[i];
      return text;
    }
    case ParamKind::Vector: {
      std::string text = "a list of ";
      if (length >= 0) text += std::to_string(length) + " ";
      else if (min_length > 0) text += "at least " + std::to_string(min_length) + " ";
      return text + "real numbers" + range_text + unit_text;
    }
    case ParamKind::Matrix: {
      std::string text = "a list of ";
      if (length >= 0) text += std::to_string(length) + " ";
      else if (min_length > 0) text += "at least " + std::to_string(min_length) + " ";
      text += "rows";
      if (cols >= 0) text += " of " + std::to_string(cols) + " real numbers";
      if (!columns.empty()) {
        text += " (or maps with keys";
        for (std::size_t i = 0; i < columns.size(); ++i) text += (i ? ", " : " ") + columns[i];
        text += ")";
      }
      return text + range_text + unit_text;
    }
  }
  return "?";
}

namespace param {
namespace {
ParamSpec make(std::string name, ParamKind kind, ParamValue fallback, std::string unit, std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = kind;
  s.default_value = std::move(fallback);
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  return s;
}
}  // namespace

ParamSpec real(std::string name, double fallback, std::string unit, std::string doc) {
  return make(std::move(name), ParamKind::Real, fallback, std::move(unit), std::move(doc));
}
ParamSpec integer(std::string name, std::int64_t fallback, std::string doc) {
  return make(std::move(name), ParamKind::Integer, fallback, "", std::move(doc));
}
ParamSpec boolean(std::string name, bool fallback, std::string doc) {
  return make(std::move(name), ParamKind::Boolean, fallback, "", std::move(doc));
}
ParamSpec text(std::string name, std::string fallback, std::string doc) {
  return make(std::move(name), ParamKind::Text, std::move(fallback), "", std::move(doc));
}
ParamSpec choice(std::string name, std::string fallback, std::vector<std::string> choices, std::string doc) {
  ParamSpec s = make(std::move(name), ParamKind::Choice, std::move(fallback), "", std::move(doc));
  s.choices = std::move(choices);
  return s;
}
ParamSpec vector(std::string name, std::vector<double> fallback, std::string unit, std::string doc) {
  return make(std::move(name), ParamKind::Vector, std::move(fallback), std::move(unit), std::move(doc));
}
ParamSpec matrix(std::string name, Eigen::MatrixXd fallback, std::string unit, std::string doc) {
  return make(std::move(name), ParamKind::Matrix, std::move(fallback), std::move(unit), std::move(doc));
}
ParamSpec path(std::string name, std::string fallback, std::string doc) {
  return make(std::move(name), ParamKind::Path, std::move(fallback), "", std::move(doc));
}
}  // namespace param

Params::Params(const std::vector<ParamSpec>* specs, std::vector<ParamValue> values)
    : specs_(specs), values_(std::move(values)) {}

const ParamValue& Params::find(std::string_view name, ParamKind expected) const {
  if (specs_ != nullptr) {
    for (std::size_t i = 0; i < specs_->size(); ++i) {
      const ParamSpec& spec = (*specs_)[i];
      if (spec.name != name) continue;
      const bool compatible = spec.kind == expected || (string_kind(spec.kind) && string_kind(expected));
      if (!compatible) {
        throw std::logic_error("block reads parameter '" + std::string(name) + "' as " + to_string(expected) +
                               " but declared it as " + to_string(spec.kind));
      }
      return values_[i];
    }
  }
  throw std::logic_error("block reads undeclared parameter '" + std::string(name) + "'");
}

double Params::real(std::string_view name) const { return std::get<double>(find(name, ParamKind::Real)); }
std::int64_t Params::integer(std::string_view name) const {
  return std::get<std::int64_t>(find(name, ParamKind::Integer));
}
bool Params::boolean(std::string_view name) const { return std::get<bool>(find(name, ParamKind::Boolean)); }
const std::string& Params::text(std::string_view name) const {
  return std::get<std::string>(find(name, ParamKind::Text));
}
const std::vector<double>& Params::vector(std::string_view name) const {
  return std::get<std::vector<double>>(find(name, ParamKind::Vector));
}
const Eigen::MatrixXd& Params::matrix(std::string_view name) const {
  return std::get<Eigen::MatrixXd>(find(name, ParamKind::Matrix));
}

}  // namespace trellis
