# The example plugin (examples/plugin, a project of its own against an installed trellis), built here against the
# tree for its test (tests/package).
add_subdirectory(plugin)
