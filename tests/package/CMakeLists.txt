# Plugins through the trellis program (plugin_test.cpp), with the example plugin (examples/plugin) and four
# plugins that are unusable in one way each (plugins/).
foreach(plugin no_entry other_interface builtin_duplicate plugin_duplicate)
  add_library(trellis_test_${plugin}_plugin MODULE plugins/${plugin}_plugin.cpp)
  target_link_libraries(trellis_test_${plugin}_plugin PRIVATE trellis_plugin trellis_warnings)
endforeach()

trellis_test(plugin_tests SOURCES plugin_test.cpp LIBS yaml-cpp)
target_compile_definitions(plugin_tests PRIVATE
  TRELLIS_CLI="$<TARGET_FILE:trellis>"
  TRELLIS_EXAMPLE_PLUGIN="$<TARGET_FILE:trellis_example_plugin>"
  TRELLIS_NO_ENTRY_PLUGIN="$<TARGET_FILE:trellis_test_no_entry_plugin>"
  TRELLIS_OTHER_INTERFACE_PLUGIN="$<TARGET_FILE:trellis_test_other_interface_plugin>"
  TRELLIS_BUILTIN_DUPLICATE_PLUGIN="$<TARGET_FILE:trellis_test_builtin_duplicate_plugin>"
  TRELLIS_PLUGIN_DUPLICATE_PLUGIN="$<TARGET_FILE:trellis_test_plugin_duplicate_plugin>")
add_dependencies(plugin_tests trellis trellis_example_plugin trellis_test_no_entry_plugin
                 trellis_test_other_interface_plugin trellis_test_builtin_duplicate_plugin
                 trellis_test_plugin_duplicate_plugin)

# The CMake package: install into a temporary prefix, build a consumer and the example plugin against it, and an
# add_subdirectory() consumer (consumer_test.sh). Configures and builds small projects: slower than a unit test.
add_test(NAME package.consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(package.consumer PROPERTIES LABELS package TIMEOUT 900)

# The Debian package: cpack, its control fields and files, and (as root) apt-get install and a run (deb_test.sh).
add_test(NAME package.deb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
set_tests_properties(package.deb PROPERTIES LABELS package TIMEOUT 1200)
