#pragma once
// Small helpers for reading YAML with positions: yaml-cpp's marks are 0-based, ours are 1-based.

#include <yaml-cpp/yaml.h>

#include <string>

#include "runtime/diagnostics.h"

namespace trellis {

inline SourceLoc loc_of(const YAML::Node& node, const std::string& file) {
  if (!node.IsDefined()) return {file, 0, 0};
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return {file, 0, 0};
  return {file, m.line + 1, m.column + 1};
}

inline const char* yaml_type_name(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return "a scalar";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Undefined: return "nothing";
  }
  return "?";
}

}  // namespace trellis
