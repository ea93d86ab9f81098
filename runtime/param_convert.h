#pragma once
// Checks one YAML value against its parameter declaration and converts it.

#include <optional>
#include <string>

#include "runtime/graph_spec.h"
#include "runtime/param.h"

namespace trellis {

// Returns the value, or nothing with the reason in `why` (what was found and what was expected).
std::optional<ParamValue> convert_param(const ParamSpec& spec, const ValueSpec& value, std::string& why);

// YAML for a parameter value (graph.yaml of a run); doubles are written so that they read back bit for bit.
YAML::Node param_to_yaml(const ParamValue& value);

}  // namespace trellis
