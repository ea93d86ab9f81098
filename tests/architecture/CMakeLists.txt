# The layering of the source tree (docs/architecture.md, "Layers"), checked on the files themselves.
trellis_test(architecture_tests SOURCES layering_test.cpp)
target_compile_definitions(architecture_tests PRIVATE TRELLIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
