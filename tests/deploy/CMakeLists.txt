# Deployment tests: fail-safe logic, DDS blocks in one process, shutdown and launcher across processes, and the
# field setup (robot, operator station, simulated robot) on loopback. Loopback only (127.0.0.1 / lo); domain ids
# 100..149 (tests/dds has 150..199); every test has an alarm, every wait a timeout.
trellis_test(deploy_failsafe_test SOURCES failsafe_test.cpp LIBS trellis_runtime trellis_blocks LABELS deploy)
if(NOT TARGET trellis_dds_blocks)
  return()
endif()
trellis_test(deploy_blocks_test SOURCES dds_blocks_test.cpp LIBS trellis_dds_blocks trellis_blocks LABELS "deploy;dds")
trellis_test(deploy_shutdown_test SOURCES shutdown_test.cpp LIBS trellis_dds_blocks trellis_blocks LABELS "deploy;dds")
target_compile_definitions(deploy_shutdown_test PRIVATE TRELLIS_CLI="$<TARGET_FILE:trellis>")
add_dependencies(deploy_shutdown_test trellis)
trellis_test(deploy_launch_test SOURCES launch_test.cpp LIBS trellis_dds_blocks LABELS "deploy;dds")
target_compile_definitions(deploy_launch_test PRIVATE TRELLIS_CLI="$<TARGET_FILE:trellis>")
add_dependencies(deploy_launch_test trellis)
# The three processes on loopback for about 33 s (robot, operator station, simulated robot).
trellis_test(deploy_field_test SOURCES field_test.cpp LIBS trellis_dds_blocks LABELS "deploy;dds;integration")
target_compile_definitions(deploy_field_test PRIVATE TRELLIS_CLI="$<TARGET_FILE:trellis>")
add_dependencies(deploy_field_test trellis)
trellis_test(deploy_graphs_test SOURCES graphs_test.cpp LIBS trellis_dds_blocks LABELS deploy)
target_compile_definitions(deploy_graphs_test PRIVATE TRELLIS_CLI="$<TARGET_FILE:trellis>")
add_dependencies(deploy_graphs_test trellis)
# Counts allocations per thread: its own binary (it replaces malloc for the whole process).
trellis_test(deploy_alloc_test SOURCES alloc_test.cpp ${PROJECT_SOURCE_DIR}/io/dds/testing/alloc_counter.cpp
             LIBS trellis_dds_blocks trellis_driver_blocks trellis_blocks LABELS "deploy;dds")
# The stick link under a flood, a second writer and a stall; the cmd_vel limits and ramp (issue 15). Domain ids
# 210..219.
trellis_test(deploy_stick_link_test SOURCES stick_link_test.cpp LIBS trellis_dds_blocks trellis_blocks
             LABELS "deploy;dds")
# The ROS 2 sensor readers, /clock and the node announcement (domain ids 224..229).
trellis_test(deploy_ros2_readers_test SOURCES ros2_readers_test.cpp LIBS trellis_dds_blocks LABELS "deploy;dds")
trellis_test(deploy_ros2_graph_test SOURCES ros2_graph_test.cpp LIBS trellis_dds_blocks trellis_driver_blocks trellis_blocks
             LABELS deploy)
