trellis_test(runtime_tests
  SOURCES test_rational.cpp test_bad_graphs.cpp test_graph_loading.cpp test_scheduler.cpp test_basic_blocks.cpp
          test_support_blocks.cpp test_realtime_executor.cpp
  LIBS trellis_runtime trellis_blocks)

# Counts allocations (it interposes the C allocator), so it is a binary of its own.
trellis_test(runtime_allocation_tests SOURCES test_allocations.cpp LIBS trellis_runtime trellis_blocks trellis_allocation_counter)

trellis_test(cli_tests SOURCES test_cli.cpp LIBS trellis_runtime)
target_compile_definitions(cli_tests PRIVATE TRELLIS_CLI="$<TARGET_FILE:trellis>")
add_dependencies(cli_tests trellis)

if(TRELLIS_BUILD_BENCH)
  add_executable(runtime_bench bench_runtime.cpp)
  target_link_libraries(runtime_bench PRIVATE trellis_runtime trellis_blocks trellis_warnings)
endif()
