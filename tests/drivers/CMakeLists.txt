# Hardware drivers (io/drivers): the pure parsers and converters on their own, then the driver blocks fed real
# byte streams through pseudo-terminals, pipes, FIFOs and socket pairs (no hardware, no network), small graphs with
# the pose assembly, the deployment variants (when the DDS blocks are built), and an allocation count.
if(NOT TARGET trellis_driver_blocks)
  return()
endif()

trellis_test(drivers_parser_tests
  SOURCES test_nmea.cpp test_geodesy.cpp test_gnss_receiver.cpp test_evdev.cpp test_can_map.cpp test_xsens.cpp
  LIBS trellis_drivers
  LABELS drivers)

set(_driver_graph_libs trellis_driver_blocks trellis_blocks trellis_runtime)
if(TARGET trellis_dds_blocks)
  list(APPEND _driver_graph_libs trellis_dds_blocks)
endif()
trellis_test(drivers_block_tests
  SOURCES test_driver_blocks.cpp test_driver_graphs.cpp
  LIBS ${_driver_graph_libs}
  LABELS drivers)

# Counts allocations (it interposes the C allocator), so it is a binary of its own.
trellis_test(drivers_allocation_tests SOURCES test_driver_allocations.cpp LIBS trellis_driver_blocks trellis_runtime
  trellis_allocation_counter
  LABELS drivers)
