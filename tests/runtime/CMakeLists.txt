trellis_test(runtime_tests
  SOURCES rational_test.cpp bad_graphs_test.cpp signal_layout_test.cpp graph_loading_test.cpp scheduler_test.cpp
          basic_blocks_test.cpp support_blocks_test.cpp realtime_executor_test.cpp param_test.cpp
          subsystem_params_test.cpp finite_signals_test.cpp hostile_graphs_test.cpp element_overrides_test.cpp
          erk_solver_test.cpp table_params_test.cpp error_cascade_test.cpp variant_wires_test.cpp log_selection_test.cpp
  LIBS trellis_runtime trellis_blocks)

# Counts allocations (it interposes the C allocator), so it is a binary of its own.
trellis_test(runtime_allocation_tests SOURCES allocations_test.cpp LIBS trellis_runtime trellis_blocks trellis_allocation_counter)

trellis_test(cli_tests SOURCES cli_test.cpp LIBS trellis_runtime)
target_compile_definitions(cli_tests PRIVATE TRELLIS_CLI="$<TARGET_FILE:trellis>" TRELLIS_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_tests trellis)

if(TRELLIS_BUILD_BENCH)
  add_executable(runtime_bench runtime_bench.cpp)
  target_link_libraries(runtime_bench PRIVATE trellis_runtime trellis_blocks trellis_warnings)
  add_executable(graph_size_bench graph_size_bench.cpp)
  target_link_libraries(graph_size_bench PRIVATE trellis_runtime trellis_blocks trellis_warnings)
endif()
