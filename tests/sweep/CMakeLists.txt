trellis_test(sweep_tests SOURCES campaign_test.cpp sampling_test.cpp run_table_test.cpp
             LIBS trellis_sweep trellis_blocks)
trellis_test(sweep_cli_tests SOURCES sweep_cli_test.cpp LIBS trellis_sweep)
target_compile_definitions(sweep_cli_tests PRIVATE TRELLIS_CLI="$<TARGET_FILE:trellis>")
find_program(TRELLIS_MPIRUN mpirun)
if(MPI_C_FOUND AND TRELLIS_MPIRUN)
  target_compile_definitions(sweep_cli_tests PRIVATE TRELLIS_MPIRUN="${TRELLIS_MPIRUN}")
endif()
add_dependencies(sweep_cli_tests trellis)

# The campaign benchmark (not a test): per-run overhead against a 60 s exp7 run, runs per second with 1 and 2
# worker processes and 2 MPI ranks. docs/performance.md, "Campaigns".
if(TRELLIS_BUILD_BENCH)
  add_executable(sweep_bench sweep_bench.cpp)
  target_link_libraries(sweep_bench PRIVATE trellis_sweep trellis_blocks trellis_warnings)
  target_compile_definitions(sweep_bench PRIVATE TRELLIS_CLI="$<TARGET_FILE:trellis>")
  if(MPI_C_FOUND AND TRELLIS_MPIRUN)
    target_compile_definitions(sweep_bench PRIVATE TRELLIS_MPIRUN="${TRELLIS_MPIRUN}")
  endif()
endif()
