# The world-side blocks (obstacle sources, disturbance, GNSS/IMU models, pose assembly, monitors) and the shared
# orchard description (graphs/orchards/): their laws, each block through BlockHarness, and small graphs.
trellis_test(world_blocks_tests
  SOURCES test_noise.cpp test_obstacles.cpp test_disturbance.cpp test_sensors.cpp test_monitors.cpp test_orchard.cpp
          test_world_graphs.cpp
  LIBS trellis_runtime trellis_blocks)

# Counts allocations (it interposes the C allocator), so it is a binary of its own.
trellis_test(world_blocks_allocation_tests SOURCES test_world_allocations.cpp LIBS trellis_runtime trellis_blocks trellis_allocation_counter)
