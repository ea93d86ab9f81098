#include "runtime/param_element.h"

#include <algorithm>
#include <sstream>

#include "runtime/param_convert.h"
#include "runtime/text_util.h"

namespace trellis {
namespace {

std::string counted(Eigen::Index n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

std::string valid_indices(Eigen::Index n) {
  if (n == 0) return "it is empty";
  if (n == 1) return "valid: 0";
  return "valid: 0 .. " + std::to_string(n - 1);
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// The unit of column `j`: the declaration's j-th when it gives one per column ("m, m, m/s, m/s, m, s"), else
// its one unit; "-" is none.
std::string column_unit(const ParamSpec& spec, Eigen::Index j, Eigen::Index cols) {
  std::vector<std::string> units;
  std::stringstream in(spec.unit);
  for (std::string u; std::getline(in, u, ',');) {
    u.erase(0, u.find_first_not_of(' '));
    units.push_back(u);
  }
  const bool per_column = static_cast<Eigen::Index>(units.size()) == cols;
  const std::string unit = per_column ? units[static_cast<std::size_t>(j)] : spec.unit;
  return unit == "-" ? "" : unit;
}

// One number of the parameter, under the name of its element ("path_motion[0].speed"), so that messages say
// which element and what it accepts.
std::optional<double> element_number(const ParamSpec& spec, const std::string& name, const std::string& unit,
                                     const ValueSpec& value, std::string& why) {
  const auto v = convert_param(param::real(name, 0.0, unit, "").in(spec.range), value, why);
  if (!v) return std::nullopt;
  return std::get<double>(*v);
}

// A whole row of `cols` numbers: a list, or a map of every field when the declaration names them.
std::optional<Eigen::RowVectorXd> row_value(const ParamSpec& spec, Eigen::Index cols, const std::string& name,
                                            const ValueSpec& value, std::string& why) {
  Eigen::RowVectorXd row(cols);
  if (value.node.IsMap() && !spec.columns.empty()) {
    const std::string fields = " (fields: " + joined(spec.columns) + ")";
    for (auto it = value.node.begin(); it != value.node.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (std::find(spec.columns.begin(), spec.columns.end(), key) == spec.columns.end()) {
        why = "parameter '" + name + "' has no field '" + excerpt(key) + "'" + fields;
        return std::nullopt;
      }
    }
    for (Eigen::Index j = 0; j < cols; ++j) {
      const std::string& field = spec.columns[static_cast<std::size_t>(j)];
      if (!value.node[field]) {
        why = "parameter '" + name + "' needs a number for '" + field + "'" + fields;
        return std::nullopt;
      }
      const auto v = element_number(spec, name + "." + field, column_unit(spec, j, cols),
                                    {value.node[field], value.loc}, why);
      if (!v) return std::nullopt;
      row[j] = *v;
    }
    return row;
  }
  const auto v = convert_param(param::vector(name, {}, spec.unit, "").in(spec.range).size(static_cast<int>(cols)),
                               value, why);
  if (!v) return std::nullopt;
  const auto& numbers = std::get<std::vector<double>>(*v);
  for (Eigen::Index j = 0; j < cols; ++j) row[j] = numbers[static_cast<std::size_t>(j)];
  return row;
}

bool apply_to_vector(const ParamSpec& spec, std::vector<double>& v, const ElementOverride& e, std::string& why) {
  const ElementSelector& s = e.element;
  const auto size = static_cast<Eigen::Index>(v.size());
  if (s.index >= size) {
    why = "parameter '" + spec.name + "' has " + counted(size, "element", "elements") + "; " + e.path() +
          " is out of range (" + valid_indices(size) + ")";
    return false;
  }
  if (s.column >= 0 || !s.field.empty()) {
    why = "element " + spec.name + "[" + std::to_string(s.index) + "] is a number, so '" + e.path() +
          "' selects nothing; write " + spec.name + "[" + std::to_string(s.index) + "]";
    return false;
  }
  const auto x = element_number(spec, e.path(), spec.unit, e.value, why);
  if (!x) return false;
  v[static_cast<std::size_t>(s.index)] = *x;
  return true;
}

bool apply_to_matrix(const ParamSpec& spec, Eigen::MatrixXd& m, const ElementOverride& e, std::string& why) {
  const ElementSelector& s = e.element;
  if (s.index >= m.rows()) {
    why = "parameter '" + spec.name + "' has " + counted(m.rows(), "row", "rows") + "; " + e.path() +
          " is out of range (" + valid_indices(m.rows()) + ")";
    return false;
  }
  if (s.column < 0 && s.field.empty()) {
    const auto row = row_value(spec, m.cols(), e.path(), e.value, why);
    if (!row) return false;
    m.row(s.index) = *row;
    return true;
  }
  Eigen::Index column = s.column;
  if (!s.field.empty()) {
    const auto named = std::find(spec.columns.begin(), spec.columns.end(), s.field);
    if (spec.columns.empty()) {
      why = "rows of parameter '" + spec.name + "' have no field names, so '" + e.path() +
            "' selects nothing; select a column by number, " + spec.name + "[" + std::to_string(s.index) + "][j] (" +
            valid_indices(m.cols()) + ")";
      return false;
    }
    if (named == spec.columns.end()) {
      why = "rows of parameter '" + spec.name + "' have no field '" + s.field + "' (fields: " + joined(spec.columns) +
            ")";
      return false;
    }
    column = named - spec.columns.begin();
  } else if (column >= m.cols()) {
    why = "rows of parameter '" + spec.name + "' have " + counted(m.cols(), "column", "columns") + "; " + e.path() +
          " is out of range (" + valid_indices(m.cols()) + ")";
    return false;
  }
  const auto x = element_number(spec, e.path(), column_unit(spec, column, m.cols()), e.value, why);
  if (!x) return false;
  m(s.index, column) = *x;
  return true;
}

// A table: a whole row (a map of fields, defaults filling the others) or one field of a row, by name.
bool apply_to_table(const ParamSpec& spec, TableRows& t, const ElementOverride& e, std::string& why) {
  const ElementSelector& s = e.element;
  const auto rows = static_cast<Eigen::Index>(t.rows.size());
  if (s.index >= rows) {
    why = "parameter '" + spec.name + "' has " + counted(rows, "row", "rows") + "; " + e.path() +
          " is out of range (" + valid_indices(rows) + ")";
    return false;
  }
  const auto row = static_cast<std::size_t>(s.index);
  if (s.column < 0 && s.field.empty()) {
    auto cells = convert_table_row(spec, e.path(), e.value, why);
    if (!cells) return false;
    t.rows[row] = std::move(*cells);
    return true;
  }
  if (s.field.empty()) {
    why = "rows of parameter '" + spec.name + "' are selected by field name, so '" + e.path() +
          "' selects nothing; write " + spec.name + "[" + std::to_string(s.index) + "].FIELD (fields: " +
          joined(t.fields) + ")";
    return false;
  }
  const int column = t.column(s.field);
  if (column < 0) {
    why = "rows of parameter '" + spec.name + "' have no field '" + s.field + "' (fields: " + joined(t.fields) + ")";
    return false;
  }
  auto cell = convert_table_cell(spec.fields[static_cast<std::size_t>(column)], e.path(), e.value, why);
  if (!cell) return false;
  t.rows[row][static_cast<std::size_t>(column)] = std::move(*cell);
  return true;
}

}  // namespace

bool apply_element_override(const ParamSpec& spec, ParamValue& value, const ElementOverride& e, std::string& why) {
  switch (spec.kind) {
    case ParamKind::Vector: return apply_to_vector(spec, std::get<std::vector<double>>(value), e, why);
    case ParamKind::Matrix: return apply_to_matrix(spec, std::get<Eigen::MatrixXd>(value), e, why);
    case ParamKind::Table: return apply_to_table(spec, std::get<TableRows>(value), e, why);
    default:
      why = "parameter '" + spec.name + "' is one value (" + spec.describe_expected() + "), not a list, so '" +
            e.path() + "' selects nothing; override it whole";
      return false;
  }
}

}  // namespace trellis
