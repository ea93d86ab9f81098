# NMPC baseline (blocks/control/nmpc, library trellis_nmpc): derivative, QP, NLP (against Ipopt), closed-loop,
# fallback and allocation tests, and the nmpc_bench benchmark executable (not a test).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# Ipopt is a test-only dependency: the reference solver.
add_library(nmpc_ipopt_reference STATIC ipopt_reference.cpp)
target_link_libraries(nmpc_ipopt_reference PUBLIC trellis_nmpc PkgConfig::IPOPT PRIVATE trellis_warnings)

trellis_test(nmpc_model_tests SOURCES model_test.cpp LIBS trellis_nmpc LABELS nmpc)
trellis_test(nmpc_qp_tests SOURCES qp_test.cpp LIBS nmpc_ipopt_reference LABELS nmpc)
trellis_test(nmpc_nlp_tests SOURCES nlp_test.cpp LIBS nmpc_ipopt_reference LABELS nmpc)
trellis_test(nmpc_closed_loop_tests SOURCES closed_loop_test.cpp LIBS trellis_nmpc LABELS nmpc)
trellis_test(nmpc_fallback_tests SOURCES fallback_test.cpp LIBS trellis_nmpc LABELS nmpc)
trellis_test(nmpc_alloc_tests SOURCES alloc_test.cpp LIBS trellis_nmpc trellis_runtime trellis_blocks LABELS nmpc)

if(TRELLIS_BUILD_BENCH)
  # Benchmark (not a test): closed-loop orchard simulation, solve-time distribution. Results in docs/nmpc.md.
  add_executable(nmpc_bench solver_bench.cpp)
  target_link_libraries(nmpc_bench PRIVATE trellis_nmpc trellis_warnings)
endif()

# The runtime blocks control.nmpc and reference.waypoints_horizon (BlockHarness), and the NMPC subsystems and
# experiment graphs (graphs/subsystems/nmpc_*.yaml, graphs/exp3.yaml, graphs/exp4.yaml) through the runtime.
trellis_test(nmpc_block_tests SOURCES block_test.cpp LIBS trellis_runtime trellis_blocks LABELS nmpc)
trellis_test(nmpc_graph_tests SOURCES graph_test.cpp LIBS trellis_runtime trellis_blocks LABELS nmpc)

if(TRELLIS_BUILD_BENCH)
  # Benchmark (not a test): compute per control tick of a graph's controller blocks (docs/paper.md, "Lyapunov
  # versus NMPC").
  add_executable(nmpc_controller_bench controller_bench.cpp)
  target_link_libraries(nmpc_controller_bench PRIVATE trellis_runtime trellis_blocks trellis_warnings)
endif()
