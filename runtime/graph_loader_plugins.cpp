// The top-level graph's plugins: list: shared libraries of blocks (runtime/plugin_loader.h), loaded while the graph
// is read, so that the compiler finds their block types like the built-in ones.

#include <filesystem>

#include "runtime/graph_loader.h"
#include "runtime/plugin_loader.h"

namespace trellis::loading {
namespace fs = std::filesystem;

void Loader::parse_plugins(const YAML::Node& list, const std::string& file, const std::string& base_dir) {
  if (!list.IsSequence()) {
    sink_.error(loc_of(list, file), std::string("'plugins' must be a list of plugin files (shared libraries, "
                                                "relative to the graph file), found ") + yaml_type_name(list));
    return;
  }
  for (const YAML::Node& entry : list) {
    const std::string name = text_of(entry, file, "a plugin file (a shared library, relative to the graph file)");
    if (name.empty()) {
      if (entry.IsScalar()) sink_.error(loc_of(entry, file), "an empty plugin file name");
      continue;
    }
    const fs::path path = fs::absolute(fs::path(base_dir) / name).lexically_normal();
    try {
      load_plugin(path.string());
      g_.plugins.push_back(path.string());
    } catch (const PluginError& e) {
      sink_.error(loc_of(entry, file), e.what());
    }
  }
}

}  // namespace trellis::loading
