# An out-of-tree block as a plugin (docs/writing-blocks.md, "A block in a plugin"). Against an installed trellis:
#   cmake -S examples/plugin -B build-plugin -DCMAKE_PREFIX_PATH=/usr/local   # where trellis is installed
#   cmake --build build-plugin
#   TRELLIS_PLUGINS=build-plugin/libtrellis_example_plugin.so trellis run examples/plugin/deadband.yaml
# Inside the trellis build (examples/CMakeLists.txt) the same target is built against the tree itself.
cmake_minimum_required(VERSION 3.25)
project(trellis_example_plugin LANGUAGES CXX)

if(NOT TARGET trellis::plugin)
  find_package(trellis 0.1 REQUIRED)
endif()

# A MODULE library (loaded with dlopen, never linked) that links only trellis::plugin, the headers: its calls into
# the runtime are resolved against the `trellis` program that loads it.
add_library(trellis_example_plugin MODULE deadband_block.cpp)
target_link_libraries(trellis_example_plugin PRIVATE trellis::plugin)
target_compile_features(trellis_example_plugin PRIVATE cxx_std_20)
