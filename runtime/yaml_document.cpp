#include "runtime/yaml_document.h"

#include <map>
#include <vector>

#include "runtime/input_file.h"
#include "runtime/yaml_util.h"
#include "runtime/text_util.h"

namespace trellis {
namespace {

// Every map below `root`, depth first with an explicit stack (no recursion on the document's depth).
void report_duplicate_keys(const YAML::Node& root, const std::string& file, DiagnosticSink& sink) {
  std::vector<YAML::Node> pending{root};
  while (!pending.empty()) {
    const YAML::Node node = pending.back();
    pending.pop_back();
    if (node.IsSequence()) {
      for (const YAML::Node& child : node) pending.push_back(child);
    } else if (node.IsMap()) {
      std::map<std::string, int> first_line;
      for (auto it = node.begin(); it != node.end(); ++it) {
        if (it->first.IsScalar()) {
          const SourceLoc at = loc_of(it->first, file);
          const auto [seen, inserted] = first_line.emplace(it->first.Scalar(), at.line);
          if (!inserted) {
            sink.error(at, "key '" + excerpt(it->first.Scalar()) + "' appears twice in this map (first at line " +
                               std::to_string(seen->second) + "); remove one");
          }
        }
        pending.push_back(it->second);
      }
    }
  }
}

}  // namespace

std::optional<YAML::Node> parse_yaml_document(const std::string& text, const std::string& file, DiagnosticSink& sink) {
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    sink.error({file, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
    return std::nullopt;
  }
  if (documents.empty()) return YAML::Node(YAML::NodeType::Null);
  if (documents.size() > 1) {
    sink.error(loc_of(documents[1], file),
               "a second YAML document ('---') begins here; a file holds one document, and the rest would be ignored");
    return std::nullopt;
  }
  const std::size_t errors_before = sink.size();
  report_duplicate_keys(documents[0], file, sink);
  if (sink.size() != errors_before) return std::nullopt;
  return documents[0];
}

std::optional<YAML::Node> load_yaml_file(const std::string& path, const SourceLoc& referenced_at, const std::string& what,
                                         DiagnosticSink& sink) {
  std::string why;
  const std::optional<std::string> text = read_input_file(path, why);
  if (!text) {
    sink.error(referenced_at, "cannot read " + what + ": " + why);
    return std::nullopt;
  }
  return parse_yaml_document(*text, path, sink);
}

}  // namespace trellis
