# The paper's controller blocks through BlockHarness, and closed-loop graph tests of the controller subsystems
# (graphs/subsystems/) with the unicycle plant, the stick model and the scripted operator.
trellis_test(controller_block_tests SOURCES controller_blocks_test.cpp LIBS trellis_runtime trellis_blocks)
trellis_test(controller_graph_tests SOURCES controller_graphs_test.cpp LIBS trellis_runtime trellis_blocks)
# Counts allocations (it interposes the C allocator), so it is a binary of its own.
trellis_test(controller_allocation_tests SOURCES controller_allocations_test.cpp LIBS trellis_runtime trellis_blocks trellis_allocation_counter)
