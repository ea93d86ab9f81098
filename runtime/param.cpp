#include "runtime/param.h"

#include <algorithm>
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

constexpr std::size_t kShownElements = 8;  // longer lists are shortened
constexpr std::size_t kShortenedTo = 3;

// "[1, 2, 3]", with ", ..." after the first `shown` of `count` elements.
std::string list_text(const double* v, std::size_t count, std::size_t shown) {
  std::string text = "[";
  for (std::size_t i = 0; i < count && i < shown; ++i) text += (i ? ", " : "") + number(v[i]);
  return text + (count > shown ? ", ...]" : "]");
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
    case ParamKind::Table: return "table";
  }
  return "?";
}

int TableRows::column(std::string_view field) const {
  const auto it = std::find(fields.begin(), fields.end(), field);
  return it == fields.end() ? -1 : static_cast<int>(it - fields.begin());
}

double TableRows::number(std::size_t row, std::string_view field) const {
  return std::get<double>(rows.at(row).at(static_cast<std::size_t>(column(field))));
}

const std::string& TableRows::text(std::size_t row, std::string_view field) const {
  return std::get<std::string>(rows.at(row).at(static_cast<std::size_t>(column(field))));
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
    case ParamKind::Table: {
      std::string text = "a list of ";
      if (length >= 0) text += std::to_string(length) + " ";
      else if (min_length > 0) text += "at least " + std::to_string(min_length) + " ";
      text += "rows, maps of the fields";
      for (std::size_t i = 0; i < fields.size(); ++i) {
        text += (i ? ", " : " ") + fields[i].name;
        if (fields[i].is_required()) text += " (required)";
      }
      return text;
    }
  }
  return "?";
}

std::string flow_text(const ParamValue& value) {
  struct Visitor {
    std::string operator()(double v) const { return number(v); }
    std::string operator()(std::int64_t v) const { return std::to_string(v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const { return v.empty() ? "\"\"" : v; }
    std::string operator()(const std::vector<double>& v) const {
      if (v.size() <= kShownElements) return list_text(v.data(), v.size(), v.size());
      return list_text(v.data(), v.size(), kShortenedTo) + " (" + std::to_string(v.size()) + " values)";
    }
    std::string operator()(const Eigen::MatrixXd& m) const {
      const auto rows = static_cast<std::size_t>(m.rows());
      const auto cols = static_cast<std::size_t>(m.cols());
      const bool whole = rows * cols <= kShownElements;
      const std::size_t shown_rows = whole ? rows : std::min<std::size_t>(rows, 1);
      std::string text = "[";
      for (std::size_t r = 0; r < shown_rows; ++r) {
        const Eigen::RowVectorXd row = m.row(static_cast<Eigen::Index>(r));
        text += (r ? ", " : "") + list_text(row.data(), cols, whole ? cols : kShortenedTo);
      }
      text += shown_rows < rows ? ", ...]" : "]";
      if (!whole) text += " (" + std::to_string(rows) + " x " + std::to_string(cols) + ")";
      return text;
    }
    // "[{do: pass, obstacle: Obs2}, ...] (3 rows)": the first row whole, then the count.
    std::string operator()(const TableRows& t) const {
      if (t.rows.empty()) return "[]";
      std::string text = "[{";
      for (std::size_t j = 0; j < t.fields.size(); ++j) {
        const TableCell& c = t.rows[0][j];
        text += (j ? ", " : "") + t.fields[j] + ": " +
                (std::holds_alternative<double>(c) ? number(std::get<double>(c)) : (*this)(std::get<std::string>(c)));
      }
      text += t.rows.size() > 1 ? "}, ...]" : "}]";
      if (t.rows.size() > 1) text += " (" + std::to_string(t.rows.size()) + " rows)";
      return text;
    }
  };
  return std::visit(Visitor{}, value);
}

std::string with_unit(double value, const std::string& unit) {
  return unit.empty() ? number(value) : number(value) + " [" + unit + "]";
}

bool ParamSpec::admits(double v) const {
  if (!std::isfinite(v) || !range.contains(v)) return false;
  return kind != ParamKind::Integer || v == std::floor(v);
}

std::string ParamSpec::out_of_range(double v) const {
  return "parameter '" + name + "' = " + number(v) + " is out of range: expected " + describe_expected();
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
ParamSpec table(std::string name, std::vector<ParamSpec> fields, std::string doc) {
  TableRows empty;
  for (const ParamSpec& f : fields) {
    const bool cell_kind = f.kind == ParamKind::Real || f.kind == ParamKind::Integer || f.kind == ParamKind::Text ||
                           f.kind == ParamKind::Choice;
    if (!cell_kind)
      throw std::invalid_argument("table '" + name + "': field '" + f.name + "' is a " + to_string(f.kind) +
                                  "; a table's fields are real, integer, text or choice");
    if (empty.column(f.name) >= 0)
      throw std::invalid_argument("table '" + name + "': two fields named '" + f.name + "'");
    empty.fields.push_back(f.name);
  }
  ParamSpec s = make(std::move(name), ParamKind::Table, std::move(empty), "", std::move(doc));
  s.fields = std::move(fields);
  return s;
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
const TableRows& Params::table(std::string_view name) const {
  return std::get<TableRows>(find(name, ParamKind::Table));
}

}  // namespace trellis
