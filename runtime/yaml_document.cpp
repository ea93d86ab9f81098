#include "runtime/yaml_document.h"

#include <map>
#include <string_view>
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

// The line (1-based) where a second document begins, 0 if none. Document markers stand at the start of a line:
// '---' starts a document (the first one may be preceded by comments only), '...' ends one, and content after an
// end marker is a new document. Block and quoted scalars cannot hold a line beginning with a marker (YAML 1.2,
// 9.1), so a scan of the lines finds every marker.
int second_document_line(const std::string& text) {
  bool content = false, ended = false;
  int line = 0;
  for (std::size_t begin = 0; begin < text.size();) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string_view row(text.data() + begin, end - begin);
    ++line;
    begin = end + 1;
    auto marker = [&](std::string_view m) {
      return row.substr(0, 3) == m && (row.size() == 3 || row[3] == ' ' || row[3] == '\t' || row[3] == '\r');
    };
    if (marker("---")) {
      if (content || ended) return line;
      continue;
    }
    if (marker("...")) {
      ended = true;
      continue;
    }
    const std::size_t first = row.find_first_not_of(" \t\r");
    if (first == std::string_view::npos || row[first] == '#') continue;
    if (ended) return line;
    content = true;
  }
  return 0;
}

}  // namespace

std::optional<YAML::Node> parse_yaml_document(const std::string& text, const std::string& file, DiagnosticSink& sink) {
  // A second document is found by its marker, not by parsing on: yaml-cpp 0.7's LoadAll can loop forever on a
  // malformed remainder (fuzz/unfixed/graph), where Load, which stops after the first document, does not.
  if (const int line = second_document_line(text); line > 0) {
    sink.error({file, line, 1},
               "a second YAML document ('---') begins here; a file holds one document, and the rest would be ignored");
    return std::nullopt;
  }
  YAML::Node document;
  try {
    document = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    sink.error({file, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
    return std::nullopt;
  }
  if (!document.IsDefined()) return YAML::Node(YAML::NodeType::Null);
  const std::size_t errors_before = sink.size();
  report_duplicate_keys(document, file, sink);
  if (sink.size() != errors_before) return std::nullopt;
  return document;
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
