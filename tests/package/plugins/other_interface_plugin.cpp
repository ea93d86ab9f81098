// A plugin built for another plugin interface: its entry points by hand, with a version this trellis does not have.
#include <vector>

#include "runtime/plugin.h"

extern "C" __attribute__((visibility("default"))) int trellis_plugin_interface_version() {
  return trellis::kPluginInterfaceVersion + 1;
}
extern "C" __attribute__((visibility("default"))) void trellis_plugin_block_types(std::vector<trellis::BlockType>*) {}
