# libFuzzer targets (TRELLIS_BUILD_FUZZERS=ON with clang; scripts/fuzz.sh builds and runs them). Each is a
# one-line main around an entry function (entry_<target>.cpp) that tests/fuzz_regressions also links, so that
# the seed corpus (corpus/<target>/) and every crash found (regressions/<target>/) run in the normal test suite.
set(_fuzz_libs_graph trellis_blocks trellis_runtime)
set(_fuzz_libs_nmea trellis_drivers)
set(_fuzz_libs_xsens trellis_drivers)
set(_fuzz_libs_can_map trellis_drivers)
set(_fuzz_libs_failsafe trellis_laws)

foreach(target graph nmea xsens can_map failsafe)
  add_executable(${target}_fuzzer ${target}_fuzzer.cpp entry_${target}.cpp)
  target_link_libraries(${target}_fuzzer PRIVATE ${_fuzz_libs_${target}} trellis_warnings)
  target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
