# The safety filter after the blend (blocks/controller/safety/filter*, docs/safety.md): its barriers against finite
# differences and one-tick simulations, its QP against a brute-force grid, the guarantee in closed loop on seeded
# random scenes; the safety.filter block and the graphs that use it; the benchmark. Label "safety" (`ctest -L safety`).
trellis_test(safety_filter_tests
  SOURCES filter_barriers_test.cpp filter_qp_test.cpp filter_closed_loop_test.cpp filter_liveness_test.cpp
  LIBS trellis_laws
  LABELS safety)

trellis_test(safety_filter_block_tests SOURCES filter_block_test.cpp LIBS trellis_runtime trellis_blocks
  trellis_allocation_counter LABELS safety)

if(TRELLIS_BUILD_BENCH)
  # Benchmark (not a test): the filter's cost per tick with 10 obstacles and 5 tree rows. Results in
  # docs/performance.md.
  add_executable(safety_filter_bench filter_bench.cpp)
  target_link_libraries(safety_filter_bench PRIVATE trellis_laws trellis_warnings)
endif()
