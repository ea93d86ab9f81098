# The world-side blocks (obstacle sources, disturbance, GNSS/IMU models, pose assembly, monitors) and the shared
# orchard description (graphs/orchards/): their laws, each block through BlockHarness, and small graphs.
trellis_test(world_blocks_tests
  SOURCES noise_test.cpp obstacles_test.cpp disturbance_test.cpp sensors_test.cpp monitors_test.cpp orchard_test.cpp
          field_frame_test.cpp world_graphs_test.cpp operator_model_test.cpp closest_pass_test.cpp base_limiter_test.cpp
  LIBS trellis_runtime trellis_blocks)

# Counts allocations (it interposes the C allocator), so it is a binary of its own.
trellis_test(world_blocks_allocation_tests SOURCES world_allocations_test.cpp LIBS trellis_runtime trellis_blocks trellis_allocation_counter)
