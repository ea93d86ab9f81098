#pragma once
// Loads plugins: shared libraries of blocks (runtime/plugin.h) named by a graph's top-level `plugins:` list
// (relative to the graph file) or by the TRELLIS_PLUGINS environment variable (a ':'-separated list of files).
// Their block types enter the same registry as the built-in ones, so `trellis blocks` lists them and the graph
// compiler reports them (unknown types, parameters) in the same words.

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/registry.h"

namespace trellis {

// Why a plugin could not be used, naming its file.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads the plugin `path` and adds its block types to `registry`; a file already loaded (the same file by another
// path, too) is not loaded again. Throws PluginError when the file cannot be loaded, lacks the entry points of
// TRELLIS_PLUGIN_BLOCKS, was built for another plugin interface, fails while listing its types, or lists a type
// that is already registered (built in, by another plugin, or twice by itself); then none of its types is added.
void load_plugin(const std::string& path, Registry& registry = Registry::global());

// The plugin files of a ':'-separated list such as TRELLIS_PLUGINS; empty entries are skipped.
std::vector<std::string> plugin_list(std::string_view colon_separated);

// The environment variable that names plugins for every command.
inline constexpr const char* kPluginsVariable = "TRELLIS_PLUGINS";

// Loads the plugins that TRELLIS_PLUGINS names (relative paths from the working directory); nothing when it is
// not set. Throws PluginError, prefixed with the variable's name.
void load_environment_plugins(Registry& registry = Registry::global());

}  // namespace trellis
