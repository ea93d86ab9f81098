#include "runtime/plugin_loader.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include "runtime/plugin.h"

namespace trellis {
namespace {
namespace fs = std::filesystem;

using InterfaceVersionFunction = int (*)();
using BlockTypesFunction = void (*)(std::vector<BlockType>*);

// The plugins loaded so far, by canonical file, and the plugin that added each block type (the built-in types are
// not listed): a file is loaded once, and a duplicate's message names where the first type came from.
struct LoadedPlugins {
  std::set<std::string> files;
  std::map<std::string, std::string> origin_of_type;
};

LoadedPlugins& loaded_plugins() {
  static LoadedPlugins loaded;
  return loaded;
}

std::string canonical_file(const std::string& path) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return ec ? path : canonical.string();
}

// A library that is loaded but not (or no longer) wanted: closed when the load fails, after the block types that
// refer to its code are gone.
struct LibraryHandle {
  void* handle = nullptr;
  ~LibraryHandle() {
    if (handle != nullptr) ::dlclose(handle);
  }
  void keep() { handle = nullptr; }
};

std::string dl_error() {
  const char* message = ::dlerror();
  return message != nullptr ? message : "unknown error";
}

// The types of the plugin `file`, from its static registrations (collected while dlopen ran them) and from
// TRELLIS_PLUGIN_BLOCKS's list.
std::vector<BlockType> plugin_types(const std::string& file, LibraryHandle& library, Registry& registry) {
  std::vector<BlockType> types;
  registry.collect_registrations(&types);
  library.handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  registry.collect_registrations(nullptr);
  if (library.handle == nullptr) throw PluginError("cannot load plugin '" + file + "': " + dl_error());

  const auto version = reinterpret_cast<InterfaceVersionFunction>(::dlsym(library.handle, "trellis_plugin_interface_version"));
  const auto list = reinterpret_cast<BlockTypesFunction>(::dlsym(library.handle, "trellis_plugin_block_types"));
  if (version == nullptr || list == nullptr) {
    throw PluginError("plugin '" + file + "' is not a trellis plugin: it has no trellis_plugin_interface_version " +
                      "and trellis_plugin_block_types (define them with TRELLIS_PLUGIN_BLOCKS(...) from " +
                      "runtime/plugin.h; docs/writing-blocks.md)");
  }
  if (const int built_for = version(); built_for != kPluginInterfaceVersion) {
    throw PluginError("plugin '" + file + "' was built for plugin interface " + std::to_string(built_for) +
                      ", this trellis has interface " + std::to_string(kPluginInterfaceVersion) +
                      ": rebuild the plugin against this trellis");
  }
  std::vector<BlockType> listed;
  try {
    list(&listed);
  } catch (const std::exception& e) {
    throw PluginError("plugin '" + file + "' failed while listing its block types: " + e.what());
  }
  for (BlockType& t : listed) types.push_back(std::move(t));
  return types;
}

// Throws unless every type has a name and a factory, and no name is registered already or listed twice.
void check_new_types(const std::string& file, const std::vector<BlockType>& types, const Registry& registry) {
  if (types.empty()) throw PluginError("plugin '" + file + "' has no block types");
  std::set<std::string> names;
  for (const BlockType& t : types) {
    if (t.name.empty() || !t.make)
      throw PluginError("plugin '" + file + "' has a block type without " + (t.name.empty() ? "a name" : "a factory") +
                        (t.name.empty() ? "" : " ('" + t.name + "')"));
    if (!names.insert(t.name).second)
      throw PluginError("plugin '" + file + "' registers block type '" + t.name + "' twice");
    if (registry.find(t.name) != nullptr) {
      const auto& origins = loaded_plugins().origin_of_type;
      const auto origin = origins.find(t.name);
      throw PluginError("plugin '" + file + "' registers block type '" + t.name + "', which " +
                        (origin == origins.end() ? std::string("is built into trellis")
                                                 : "plugin '" + origin->second + "' registered already") +
                        "; give the plugin's types a family of their own (\"myfamily.kind\")");
    }
  }
}

}  // namespace

void load_plugin(const std::string& path, Registry& registry) {
  const std::string file = canonical_file(path);
  LoadedPlugins& loaded = loaded_plugins();
  if (loaded.files.count(file)) return;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw PluginError("plugin '" + file + "' does not exist or is not a file");

  LibraryHandle library;  // declared before the types, so that they are destroyed before the library is closed
  std::vector<BlockType> types = plugin_types(file, library, registry);
  check_new_types(file, types, registry);
  for (BlockType& t : types) {
    loaded.origin_of_type[t.name] = file;
    registry.add(std::move(t));
  }
  // Never closed: the registry's factories are code of the library.
  library.keep();
  loaded.files.insert(file);
}

std::vector<std::string> plugin_list(std::string_view colon_separated) {
  std::vector<std::string> files;
  std::size_t start = 0;
  while (start <= colon_separated.size()) {
    const std::size_t end = std::min(colon_separated.find(':', start), colon_separated.size());
    if (end > start) files.emplace_back(colon_separated.substr(start, end - start));
    start = end + 1;
  }
  return files;
}

void load_environment_plugins(Registry& registry) {
  const char* value = std::getenv(kPluginsVariable);
  if (value == nullptr) return;
  for (const std::string& file : plugin_list(value)) {
    try {
      load_plugin(file, registry);
    } catch (const PluginError& e) {
      throw PluginError(std::string(kPluginsVariable) + ": " + e.what());
    }
  }
}

}  // namespace trellis
