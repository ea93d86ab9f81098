#include "runtime/param_convert.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>

namespace trellis {
namespace {

std::optional<double> scalar_real(const YAML::Node& n) {
  if (!n.IsScalar()) return std::nullopt;
  const std::string& s = n.Scalar();
  double v = 0.0;
  const char* begin = s.data() + (!s.empty() && s[0] == '+' ? 1 : 0);
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string shown(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  if (n.IsMap()) return "a map";
  return "nothing";
}

bool check_range(const ParamSpec& spec, double v, std::string& why) {
  if (spec.admits(v)) return true;
  why = spec.out_of_range(v);
  return false;
}

std::optional<std::vector<double>> real_list(const ParamSpec& spec, const YAML::Node& n, std::string& why) {
  std::vector<double> values;
  for (const YAML::Node& e : n) {
    const auto v = scalar_real(e);
    if (!v) {
      why = "parameter '" + spec.name + "': element " + shown(e) + " is not a finite real number; expected " +
            spec.describe_expected();
      return std::nullopt;
    }
    if (!check_range(spec, *v, why)) return std::nullopt;
    values.push_back(*v);
  }
  return values;
}

}  // namespace

std::optional<TableCell> convert_table_cell(const ParamSpec& field, const std::string& name, const ValueSpec& value,
                                            std::string& why) {
  ParamSpec named = field;
  named.name = name;
  const auto v = convert_param(named, value, why);
  if (!v) return std::nullopt;
  if (const auto* i = std::get_if<std::int64_t>(&*v)) return static_cast<double>(*i);
  if (const auto* d = std::get_if<double>(&*v)) return *d;
  return std::get<std::string>(*v);
}

std::optional<std::vector<TableCell>> convert_table_row(const ParamSpec& spec, const std::string& name,
                                                        const ValueSpec& value, std::string& why) {
  const YAML::Node& row = value.node;
  std::string fields;
  for (const ParamSpec& f : spec.fields) fields += (fields.empty() ? "" : ", ") + f.name;
  if (!row.IsMap()) {
    why = "parameter '" + name + "' is " + shown(row) + "; expected a map of the fields " + fields;
    return std::nullopt;
  }
  for (auto it = row.begin(); it != row.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : std::string();
    const bool known = std::any_of(spec.fields.begin(), spec.fields.end(), [&](const ParamSpec& f) { return f.name == key; });
    if (!known) {
      why = "parameter '" + name + "' has no field '" + key + "' (fields: " + fields + ")";
      return std::nullopt;
    }
  }
  std::vector<TableCell> cells;
  for (const ParamSpec& f : spec.fields) {
    const std::string field_name = name + "." + f.name;
    if (const YAML::Node e = row[f.name]) {
      auto cell = convert_table_cell(f, field_name, {e, value.loc}, why);
      if (!cell) return std::nullopt;
      cells.push_back(std::move(*cell));
    } else if (f.is_required()) {
      why = "parameter '" + field_name + "' is required in every row; expected " + f.describe_expected();
      return std::nullopt;
    } else if (const auto* i = std::get_if<std::int64_t>(&*f.default_value)) {
      cells.emplace_back(static_cast<double>(*i));
    } else if (const auto* d = std::get_if<double>(&*f.default_value)) {
      cells.emplace_back(*d);
    } else {
      cells.emplace_back(std::get<std::string>(*f.default_value));
    }
  }
  return cells;
}

std::optional<ParamValue> convert_param(const ParamSpec& spec, const ValueSpec& value, std::string& why) {
  const YAML::Node& n = value.node;
  const std::string expected = "expected " + spec.describe_expected();
  switch (spec.kind) {
    case ParamKind::Real: {
      const auto v = scalar_real(n);
      if (!v) {
        why = "parameter '" + spec.name + "' = " + shown(n) + " is not a finite real number; " + expected;
        return std::nullopt;
      }
      if (!check_range(spec, *v, why)) return std::nullopt;
      return *v;
    }
    case ParamKind::Integer: {
      std::int64_t v = 0;
      bool ok = n.IsScalar();
      if (ok) {
        const std::string& s = n.Scalar();
        const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        ok = ec == std::errc() && ptr == s.data() + s.size();
      }
      if (!ok) {
        why = "parameter '" + spec.name + "' = " + shown(n) + " is not an integer; " + expected;
        return std::nullopt;
      }
      if (!check_range(spec, static_cast<double>(v), why)) return std::nullopt;
      return v;
    }
    case ParamKind::Boolean: {
      if (n.IsScalar()) {
        const std::string& s = n.Scalar();
        if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
        if (s == "false" || s == "False" || s == "no" || s == "off") return false;
      }
      why = "parameter '" + spec.name + "' = " + shown(n) + " is not a boolean; " + expected;
      return std::nullopt;
    }
    case ParamKind::Text:
      if (!n.IsScalar()) {
        why = "parameter '" + spec.name + "' = " + shown(n) + " is not a string; " + expected;
        return std::nullopt;
      }
      return n.Scalar();
    case ParamKind::Choice: {
      if (n.IsScalar()) {
        for (const auto& c : spec.choices) {
          if (c == n.Scalar()) return c;
        }
      }
      why = "parameter '" + spec.name + "' = " + shown(n) + " is not allowed; " + expected;
      return std::nullopt;
    }
    case ParamKind::Path: {
      if (!n.IsScalar()) {
        why = "parameter '" + spec.name + "' = " + shown(n) + " is not a path; " + expected;
        return std::nullopt;
      }
      const std::string& s = n.Scalar();
      if (s.empty()) return std::string();
      namespace fs = std::filesystem;
      // Relative to the file that wrote it; command-line values are relative to the working directory.
      fs::path base = value.loc.line > 0 ? fs::path(value.loc.file).parent_path() : fs::current_path();
      fs::path p = fs::path(s).is_absolute() ? fs::path(s) : base / s;
      return fs::absolute(p).lexically_normal().string();
    }
    case ParamKind::Vector: {
      std::vector<double> values;
      if (n.IsScalar() && spec.length == 1) {
        auto v = real_list(spec, YAML::Load("[" + n.Scalar() + "]"), why);
        if (!v) return std::nullopt;
        values = *v;
      } else if (n.IsSequence()) {
        auto v = real_list(spec, n, why);
        if (!v) return std::nullopt;
        values = std::move(*v);
      } else {
        why = "parameter '" + spec.name + "' = " + shown(n) + " is not a list; " + expected;
        return std::nullopt;
      }
      const int size = static_cast<int>(values.size());
      if ((spec.length >= 0 && size != spec.length) || size < spec.min_length) {
        why = "parameter '" + spec.name + "' has " + std::to_string(size) + " elements; " + expected;
        return std::nullopt;
      }
      return values;
    }
    case ParamKind::Matrix: {
      if (const auto v = scalar_real(n)) {
        if (!check_range(spec, *v, why)) return std::nullopt;
        if (spec.cols > 1 || spec.length > 1) {
          why = "parameter '" + spec.name + "' = " + shown(n) + " is a single number; " + expected;
          return std::nullopt;
        }
        return Eigen::MatrixXd::Constant(1, 1, *v);
      }
      if (!n.IsSequence()) {
        why = "parameter '" + spec.name + "' = " + shown(n) + " is not a list of rows; " + expected;
        return std::nullopt;
      }
      std::vector<std::vector<double>> rows;
      for (const YAML::Node& row : n) {
        if (row.IsMap() && !spec.columns.empty()) {
          std::vector<double> r;
          for (const auto& c : spec.columns) {
            const YAML::Node e = row[c];
            const auto v = e ? scalar_real(e) : std::nullopt;
            if (!v) {
              why = "parameter '" + spec.name + "': row " + std::to_string(rows.size()) + " needs a number for '" + c +
                    "'; " + expected;
              return std::nullopt;
            }
            if (!check_range(spec, *v, why)) return std::nullopt;
            r.push_back(*v);
          }
          if (row.size() != spec.columns.size()) {
            why = "parameter '" + spec.name + "': row " + std::to_string(rows.size()) + " has keys other than the columns; " + expected;
            return std::nullopt;
          }
          rows.push_back(std::move(r));
        } else if (row.IsSequence()) {
          auto r = real_list(spec, row, why);
          if (!r) return std::nullopt;
          rows.push_back(std::move(*r));
        } else {
          why = "parameter '" + spec.name + "': row " + std::to_string(rows.size()) + " is " + shown(row) + "; " + expected;
          return std::nullopt;
        }
      }
      const int nrows = static_cast<int>(rows.size());
      if ((spec.length >= 0 && nrows != spec.length) || nrows < spec.min_length) {
        why = "parameter '" + spec.name + "' has " + std::to_string(nrows) + " rows; " + expected;
        return std::nullopt;
      }
      const int ncols = nrows == 0 ? std::max(spec.cols, 0) : static_cast<int>(rows[0].size());
      for (int r = 0; r < nrows; ++r) {
        const int c = static_cast<int>(rows[r].size());
        if (c != ncols || (spec.cols >= 0 && c != spec.cols)) {
          why = "parameter '" + spec.name + "': row " + std::to_string(r) + " has " + std::to_string(c) + " columns; " + expected;
          return std::nullopt;
        }
      }
      Eigen::MatrixXd m(nrows, ncols);
      for (int r = 0; r < nrows; ++r)
        for (int c = 0; c < ncols; ++c) m(r, c) = rows[r][c];
      return m;
    }
    case ParamKind::Table: {
      if (!n.IsSequence()) {
        why = "parameter '" + spec.name + "' = " + shown(n) + " is not a list of rows; " + expected;
        return std::nullopt;
      }
      TableRows table;
      for (const ParamSpec& f : spec.fields) table.fields.push_back(f.name);
      for (const YAML::Node& row : n) {
        auto cells = convert_table_row(spec, spec.name + "[" + std::to_string(table.rows.size()) + "]",
                                       {row, value.loc}, why);
        if (!cells) return std::nullopt;
        table.rows.push_back(std::move(*cells));
      }
      const int nrows = static_cast<int>(table.rows.size());
      if ((spec.length >= 0 && nrows != spec.length) || nrows < spec.min_length) {
        why = "parameter '" + spec.name + "' has " + std::to_string(nrows) + " rows; " + expected;
        return std::nullopt;
      }
      return table;
    }
  }
  why = "unsupported parameter kind";
  return std::nullopt;
}

namespace {

YAML::Node real_node(double v) {
  char text[32];
  const auto [ptr, ec] = std::to_chars(text, text + sizeof text, v);
  return YAML::Node(std::string(text, ptr));
}

}  // namespace

YAML::Node param_to_yaml(const ParamValue& value) {
  struct Visitor {
    YAML::Node operator()(double v) const { return real_node(v); }
    YAML::Node operator()(std::int64_t v) const { return YAML::Node(std::to_string(v)); }
    YAML::Node operator()(bool v) const { return YAML::Node(v ? "true" : "false"); }
    YAML::Node operator()(const std::string& v) const { return YAML::Node(v); }
    YAML::Node operator()(const std::vector<double>& v) const {
      YAML::Node list(YAML::NodeType::Sequence);
      for (double e : v) list.push_back(real_node(e));
      list.SetStyle(YAML::EmitterStyle::Flow);
      return list;
    }
    YAML::Node operator()(const Eigen::MatrixXd& m) const {
      YAML::Node rows(YAML::NodeType::Sequence);
      for (int r = 0; r < m.rows(); ++r) {
        YAML::Node row(YAML::NodeType::Sequence);
        for (int c = 0; c < m.cols(); ++c) row.push_back(real_node(m(r, c)));
        row.SetStyle(YAML::EmitterStyle::Flow);
        rows.push_back(row);
      }
      return rows;
    }
    YAML::Node operator()(const TableRows& t) const {
      YAML::Node rows(YAML::NodeType::Sequence);
      for (const auto& cells : t.rows) {
        YAML::Node row(YAML::NodeType::Map);
        for (std::size_t j = 0; j < t.fields.size(); ++j) {
          const TableCell& c = cells[j];
          row[t.fields[j]] = std::holds_alternative<double>(c) ? real_node(std::get<double>(c))
                                                               : YAML::Node(std::get<std::string>(c));
        }
        row.SetStyle(YAML::EmitterStyle::Flow);
        rows.push_back(row);
      }
      return rows;
    }
  };
  return std::visit(Visitor{}, value);
}

}  // namespace trellis
