# DDS transport tests: loopback only (127.0.0.1 / lo), each test on its own domain id (150..199 belong to
# tests/dds; 200..209 security_test.cpp) with a discovery tag unique to the process, 60 s alarm per test.
if(NOT TRELLIS_WITH_DDS)
  return()
endif()
find_package(CycloneDDS REQUIRED)   # imported targets are per directory; also brings idlc_generate()

# ROS 2 look-alike types for the interoperability test (no XTypes type information, unbounded strings).
idlc_generate(TARGET trellis_dds_test_idl FILES ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_like.idl
              ${CMAKE_CURRENT_SOURCE_DIR}/idl/ros2_graph_like.idl
              DEFAULT_EXTENSIBILITY final NO_TYPE_INFO)
add_library(trellis_dds_test_types STATIC)
target_link_libraries(trellis_dds_test_types PRIVATE trellis_dds_test_idl PUBLIC CycloneDDS::ddsc)
target_include_directories(trellis_dds_test_types PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

# The other process of the cross-process tests.
add_executable(trellis_dds_peer peer_main.cpp)
target_link_libraries(trellis_dds_peer PRIVATE trellis_dds trellis_dds_test_types GTest::gtest trellis_warnings)

trellis_test(dds_config_test SOURCES config_test.cpp LIBS trellis_dds LABELS dds)
trellis_test(dds_transport_test SOURCES transport_test.cpp LIBS trellis_dds LABELS dds)
trellis_test(dds_cross_process_test SOURCES cross_process_test.cpp LIBS trellis_dds LABELS dds)
target_compile_definitions(dds_cross_process_test PRIVATE TRELLIS_DDS_PEER="$<TARGET_FILE:trellis_dds_peer>")
add_dependencies(dds_cross_process_test trellis_dds_peer)
# Counts allocations: its own binary, since it replaces malloc for the whole process.
trellis_test(dds_alloc_test SOURCES alloc_test.cpp ${PROJECT_SOURCE_DIR}/io/dds/testing/alloc_counter.cpp
             LIBS trellis_dds LABELS dds)
target_compile_definitions(dds_alloc_test PRIVATE TRELLIS_DDS_PEER="$<TARGET_FILE:trellis_dds_peer>")
add_dependencies(dds_alloc_test trellis_dds_peer)

# DDS Security: keystores made at test time by scripts/make-security.sh (needs openssl), peers in other processes.
add_executable(trellis_dds_security_peer security_peer_main.cpp)
target_link_libraries(trellis_dds_security_peer PRIVATE trellis_dds trellis_warnings)
trellis_test(dds_security_test SOURCES security_test.cpp LIBS trellis_dds LABELS dds)
target_compile_definitions(dds_security_test PRIVATE
  TRELLIS_DDS_SECURITY_PEER="$<TARGET_FILE:trellis_dds_security_peer>"
  TRELLIS_MAKE_SECURITY="${PROJECT_SOURCE_DIR}/scripts/make-security.sh" TRELLIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(dds_security_test trellis_dds_security_peer)
# trellis launch with a security: section (needs the CLI and the DDS blocks).
if(TARGET trellis_dds_blocks)
  trellis_test(dds_security_launch_test SOURCES security_launch_test.cpp LIBS trellis_dds_blocks LABELS "dds;deploy")
  target_compile_definitions(dds_security_launch_test PRIVATE TRELLIS_CLI="$<TARGET_FILE:trellis>"
    TRELLIS_MAKE_SECURITY="${PROJECT_SOURCE_DIR}/scripts/make-security.sh" TRELLIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(dds_security_launch_test trellis)
endif()
# Reader::take_each (the stick's take-all): order, writers, the batch bound, allocations. Its own binary (the
# allocation counter replaces malloc); domain ids 217..219.
trellis_test(dds_take_each_test SOURCES take_each_test.cpp ${PROJECT_SOURCE_DIR}/io/dds/testing/alloc_counter.cpp
             LIBS trellis_dds LABELS dds)
# ROS 2 wire formats (XCDR1 bytes of the new ROS types against hand-computed ones) and ros_discovery_info read back
# by a plain Cyclone reader without type information. Domain ids 220..224.
trellis_test(dds_ros2_wire_test SOURCES ros2_wire_test.cpp LIBS trellis_dds trellis_dds_test_types LABELS dds)
