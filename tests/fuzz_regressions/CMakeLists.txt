# The fuzzers' seed corpora and every crash they found (fuzz/corpus/, fuzz/regressions/), replayed through the
# fuzzers' own entry functions in the normal (gcc) build.
if(NOT TARGET trellis_drivers)
  return()
endif()

file(GLOB _fuzz_entries CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fuzz/entry_*.cpp)
trellis_test(fuzz_regression_tests
  SOURCES fuzz_regressions_test.cpp ${_fuzz_entries}
  LIBS trellis_blocks trellis_runtime trellis_drivers
  LABELS fuzz)
