#pragma once
// Parsing a YAML file strictly: one document only (a second one would be ignored silently) and no key twice in a
// map (yaml-cpp keeps both, and a lookup finds the first, so a second `blocks:` would never be read). Every
// problem is reported at its file:line:column.

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>

#include "runtime/diagnostics.h"

namespace trellis {

// The one document of `text` (a null node for an empty file), or nothing after reporting to `sink`.
std::optional<YAML::Node> parse_yaml_document(const std::string& text, const std::string& file, DiagnosticSink& sink);

// Reads `path` (a regular file under the input size limit, runtime/input_file.h) and parses it as above. A file
// that cannot be read is reported at `referenced_at` (where the file was named), as "cannot read <what> ...".
std::optional<YAML::Node> load_yaml_file(const std::string& path, const SourceLoc& referenced_at, const std::string& what,
                                         DiagnosticSink& sink);

}  // namespace trellis
