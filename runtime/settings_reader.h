#pragma once
// A YAML map of named settings read against parameter declarations, for files that are not graphs (launch files,
// and later campaign files): the same kinds, defaults, ranges and messages as block parameters, and every problem
// at its file:line:column, like the graph loader's.

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "runtime/diagnostics.h"
#include "runtime/param.h"

namespace trellis {

// Reports every key of `map` that is neither in `allowed` nor in `also_allowed` ("unknown key 'x' in <where>
// (expected one of: ...)").
void check_keys(const YAML::Node& map, const std::string& file, const std::set<std::string>& allowed,
                const std::string& where, DiagnosticSink& sink);

// Reads `map`, written in `file`, against `specs`: unknown keys (other than `caller_keys`, which the caller reads
// itself), missing required settings, and values of the wrong kind or outside their range go to `sink`. Returns
// the checked values with the defaults filled in; read them only when `sink` is empty (a value in error keeps
// its default, a missing required one reads as 0 or ""). Relative Path settings are resolved against `file`.
// `specs` must outlive the result.
Params read_settings(const YAML::Node& map, const std::string& file, const std::vector<ParamSpec>& specs,
                     const std::set<std::string>& caller_keys, const std::string& where, DiagnosticSink& sink);

}  // namespace trellis
