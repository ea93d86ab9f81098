trellis_test(sweep_tests SOURCES campaign_test.cpp sampling_test.cpp run_table_test.cpp
             LIBS trellis_sweep trellis_blocks)
trellis_test(sweep_cli_tests SOURCES sweep_cli_test.cpp LIBS trellis_sweep)
target_compile_definitions(sweep_cli_tests PRIVATE TRELLIS_CLI="$<TARGET_FILE:trellis>")
find_program(TRELLIS_MPIRUN mpirun)
if(MPI_C_FOUND AND TRELLIS_MPIRUN)
  target_compile_definitions(sweep_cli_tests PRIVATE TRELLIS_MPIRUN="${TRELLIS_MPIRUN}")
endif()
add_dependencies(sweep_cli_tests trellis)
