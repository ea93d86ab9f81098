#pragma once
// Checks one YAML value against its parameter declaration and converts it.

#include <optional>
#include <string>

#include "runtime/graph_spec.h"
#include "runtime/param.h"

namespace trellis {

// Returns the value, or nothing with the reason in `why` (what was found and what was expected).
std::optional<ParamValue> convert_param(const ParamSpec& spec, const ValueSpec& value, std::string& why);

// One row of a table parameter (a map of its fields; the declaration's defaults fill the fields it leaves out),
// checked under the name `name` ("intents[2]"), so that messages name the row and the field.
std::optional<std::vector<TableCell>> convert_table_row(const ParamSpec& table, const std::string& name,
                                                        const ValueSpec& value, std::string& why);
// One field of a table row, checked under the name `name` ("intents[2].side").
std::optional<TableCell> convert_table_cell(const ParamSpec& field, const std::string& name, const ValueSpec& value,
                                            std::string& why);

// YAML for a parameter value (graph.yaml of a run); doubles are written so that they read back bit for bit.
YAML::Node param_to_yaml(const ParamValue& value);

}  // namespace trellis
