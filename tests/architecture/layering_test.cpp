// The picture of docs/architecture.md ("Layers"), as a test: every project #include of every source file under
// runtime/, blocks/, io/ and apps/ must point at its own layer or a lower one, and the folders must not include
// each other in a cycle. A new folder must be given a layer here before its files may include anything.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = TRELLIS_SOURCE_DIR;

// A layer: the folder prefixes it owns and the layers whose headers it may include (its own is implied).
struct Layer {
  std::string name;
  std::vector<std::string> prefixes;
  std::vector<std::string> may_include;
};

// Lowest first. The controller (what runs on the robot) and the world (what only a simulation has) are
// independent: the deployment swaps world blocks for io blocks, so no controller file may need a world file.
const std::vector<Layer>& layers() {
  static const std::vector<Layer> kLayers = {
      {"runtime", {"runtime/"}, {}},
      {"library", {"blocks/library/"}, {"runtime"}},
      {"controller", {"blocks/controller/"}, {"runtime", "library"}},
      {"world", {"blocks/world/"}, {"runtime", "library"}},
      {"monitor", {"blocks/monitor/"}, {"runtime", "library", "world"}},
      {"io", {"io/"}, {"runtime", "library", "controller", "world", "monitor"}},
      {"apps", {"apps/"}, {"runtime", "library", "controller", "world", "monitor", "io"}},
  };
  return kLayers;
}

const Layer* layer_of(const std::string& path) {
  for (const Layer& l : layers()) {
    for (const std::string& p : l.prefixes) {
      if (path.starts_with(p)) return &l;
    }
  }
  return nullptr;
}

struct Include {
  std::string file;    // repository-relative, "blocks/controller/safety/cbf.h"
  int line = 0;
  std::string target;  // as written: "runtime/block.h"
};

bool is_source(const fs::path& p) {
  const std::string ext = p.extension().string();
  return ext == ".h" || ext == ".hpp" || ext == ".cpp" || ext == ".c";
}

// Every `#include "..."` of the project's source folders. Generated and system headers (<...>) are not ours.
std::vector<Include> project_includes() {
  static const std::regex kInclude(R"(^\s*#\s*include\s+\"([^\"]+)\")");
  std::vector<Include> found;
  for (const char* top : {"runtime", "blocks", "io", "apps"}) {
    for (const auto& entry : fs::recursive_directory_iterator(kRoot / top)) {
      if (!entry.is_regular_file() || !is_source(entry.path())) continue;
      const std::string rel = fs::relative(entry.path(), kRoot).generic_string();
      std::ifstream in(entry.path());
      std::string text;
      for (int n = 1; std::getline(in, text); ++n) {
        std::smatch m;
        if (std::regex_search(text, m, kInclude)) found.push_back({rel, n, m[1].str()});
      }
    }
  }
  return found;
}

bool names_a_project_file(const std::string& target) { return fs::exists(kRoot / target); }

TEST(Layering, TheSourceTreeHasIncludesToCheck) {
  // Guards the test itself: a wrong root or pattern would make every other check pass on nothing.
  const std::vector<Include> all = project_includes();
  EXPECT_GT(all.size(), 300u);
  EXPECT_TRUE(std::any_of(all.begin(), all.end(), [](const Include& i) { return i.target == "runtime/block.h"; }));
}

TEST(Layering, EverySourceFolderHasALayer) {
  for (const Include& inc : project_includes()) {
    EXPECT_NE(layer_of(inc.file), nullptr) << inc.file << " is in no layer of tests/architecture/layering_test.cpp";
  }
}

TEST(Layering, NoLayerIncludesAHigherOne) {
  for (const Include& inc : project_includes()) {
    const Layer* from = layer_of(inc.file);
    if (from == nullptr || !names_a_project_file(inc.target)) continue;  // a generated header (idlc), or a sibling
    const Layer* to = layer_of(inc.target);
    ASSERT_NE(to, nullptr) << inc.file << ":" << inc.line << " includes " << inc.target << ", which is in no layer";
    const bool allowed = to == from || std::find(from->may_include.begin(), from->may_include.end(), to->name) !=
                                           from->may_include.end();
    EXPECT_TRUE(allowed) << inc.file << ":" << inc.line << " (" << from->name << ") includes " << inc.target << " ("
                         << to->name << ")";
  }
}

// Folders, not files, must form no cycle: blocks/controller/reference may use blocks/controller/tracking, but
// then not the other way round.
TEST(Layering, FoldersIncludeEachOtherWithoutCycles) {
  std::map<std::string, std::set<std::string>> uses;
  for (const Include& inc : project_includes()) {
    if (!names_a_project_file(inc.target)) continue;
    const std::string from = fs::path(inc.file).parent_path().generic_string();
    const std::string to = fs::path(inc.target).parent_path().generic_string();
    if (from != to) uses[from].insert(to);
  }
  std::map<std::string, int> state;  // 0 unvisited, 1 on the path, 2 done
  std::vector<std::string> path;
  std::vector<std::string> cycle;
  // Recursion depth is bounded by the number of folders (a few dozen).
  std::function<bool(const std::string&)> visit = [&](const std::string& folder) {
    state[folder] = 1;
    path.push_back(folder);
    for (const std::string& next : uses[folder]) {
      if (state[next] == 1) {
        cycle.assign(std::find(path.begin(), path.end(), next), path.end());
        cycle.push_back(next);
        return true;
      }
      if (state[next] == 0 && visit(next)) return true;
    }
    path.pop_back();
    state[folder] = 2;
    return false;
  };
  std::vector<std::string> folders;
  for (const auto& [folder, _] : uses) folders.push_back(folder);
  for (const std::string& folder : folders) {
    if (state[folder] == 0 && visit(folder)) break;
  }
  std::string shown;
  for (const std::string& f : cycle) shown += (shown.empty() ? "" : " -> ") + f;
  EXPECT_TRUE(cycle.empty()) << "folder cycle: " << shown;
}

}  // namespace
