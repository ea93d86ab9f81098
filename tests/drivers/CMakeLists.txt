# Hardware drivers (io/drivers): the pure parsers and converters on their own, then the driver blocks fed real
# byte streams through pseudo-terminals, pipes, FIFOs and socket pairs (no hardware, no network), small graphs with
# the pose assembly, the deployment variants (when the DDS blocks are built), and an allocation count.
if(NOT TARGET trellis_driver_blocks)
  return()
endif()

trellis_test(drivers_parser_tests
  SOURCES nmea_test.cpp geodesy_test.cpp gnss_receiver_test.cpp evdev_test.cpp can_map_test.cpp xsens_test.cpp
  LIBS trellis_drivers
  LABELS drivers)

set(_driver_graph_libs trellis_driver_blocks trellis_blocks trellis_runtime)
if(TARGET trellis_dds_blocks)
  list(APPEND _driver_graph_libs trellis_dds_blocks)
endif()
trellis_test(drivers_block_tests
  SOURCES driver_blocks_test.cpp driver_graphs_test.cpp
  LIBS ${_driver_graph_libs}
  LABELS drivers)

# Counts allocations (it interposes the C allocator), so it is a binary of its own.
trellis_test(drivers_allocation_tests SOURCES driver_allocations_test.cpp LIBS trellis_driver_blocks trellis_runtime
  trellis_allocation_counter
  LABELS drivers)
