#pragma once
// What a plugin defines: a shared library of blocks built outside this repository, which `trellis` loads at start
// (runtime/plugin_loader.h; docs/writing-blocks.md, "A block in a plugin"). One .cpp file of the plugin lists its
// block types:
//
//   TRELLIS_PLUGIN_BLOCKS(deadband_type(), other_type());
//
// The plugin compiles against the headers only (CMake target trellis::plugin) and uses the runtime inside the
// program, so that its blocks enter the program's registry.

#include <vector>

#include "runtime/registry.h"

namespace trellis {

// Raised when a change to Block, BlockType, Declarations or the parameter types makes plugins built against an
// earlier trellis unusable; the loader refuses a plugin built for another version, by name.
inline constexpr int kPluginInterfaceVersion = 1;

}  // namespace trellis

// The plugin's two entry points (C names, so that the loader finds them with dlsym): the interface version it was
// built for, and its block types.
#define TRELLIS_PLUGIN_BLOCKS(...)                                                                                 \
  extern "C" __attribute__((visibility("default"))) int trellis_plugin_interface_version() {                     \
    return ::trellis::kPluginInterfaceVersion;                                                                     \
  }                                                                                                                \
  extern "C" __attribute__((visibility("default"))) void trellis_plugin_block_types(                             \
      std::vector<::trellis::BlockType>* types) {                                                                  \
    *types = {__VA_ARGS__};                                                                                        \
  }                                                                                                                \
  static_assert(true, "a semicolon follows TRELLIS_PLUGIN_BLOCKS(...)")
