# trellis_dds: the Cyclone DDS transport under the DDS blocks. ROS 2 wire conventions (topics rt/<name>, types
# <pkg>::msg::dds_::<Name>_, plain CDR, final, keyless); see docs/dds.md.
if(NOT TRELLIS_WITH_DDS)
  return()
endif()

find_package(CycloneDDS REQUIRED)   # target CycloneDDS::ddsc, function idlc_generate() (needs cyclonedds-tools)

# Message types: one IDL file per ROS 2 package. Order matters only for readability; idlc follows #include.
set(_trellis_idl
  ${CMAKE_CURRENT_SOURCE_DIR}/idl/builtin_interfaces.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/idl/std_msgs.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/idl/geometry_msgs.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/idl/nav_msgs.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/idl/sensor_msgs.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/idl/tf2_msgs.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/idl/rosgraph_msgs.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/idl/rmw_dds_common.idl
  ${CMAKE_CURRENT_SOURCE_DIR}/idl/trellis_msgs.idl)
# DEPENDS (forwarded to idlc_generate_generic): every generated file depends on every IDL file, since they include
# one another and idlc's custom commands only know their own input.
idlc_generate(TARGET trellis_dds_idl FILES ${_trellis_idl}
              INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl
              DEFAULT_EXTENSIBILITY final
              DEPENDS ${_trellis_idl})

# The generated C type support, compiled without our warning flags (it is not our code).
add_library(trellis_dds_types STATIC)
# The idlc target (generated sources) only while building; installed, the generated headers are in include/trellis/idl.
target_link_libraries(trellis_dds_types PRIVATE $<BUILD_INTERFACE:trellis_dds_idl> PUBLIC CycloneDDS::ddsc)
target_include_directories(trellis_dds_types PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/trellis/idl>)
set_target_properties(trellis_dds_types PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(trellis_dds STATIC
  ${CMAKE_CURRENT_SOURCE_DIR}/error.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/config.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/qos.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/participant.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/security.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/endpoint.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2/sim_clock.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/ros2/discovery_info.cpp)
target_link_libraries(trellis_dds PUBLIC trellis_headers trellis_dds_types CycloneDDS::ddsc PRIVATE trellis_warnings)

# DDS Security (security.cpp): OpenSSL checks the files before Cyclone loads them; Cyclone's plugins are loaded
# by path, since Debian installs them outside the loader's search path (<libdir>/libddsc0debian/).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(trellis_dds PRIVATE OpenSSL::Crypto)
find_path(TRELLIS_DDS_SECURITY_PLUGIN_DIR libdds_security_auth.so
          HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian /usr/lib/libddsc0debian
          PATH_SUFFIXES libddsc0debian
          DOC "folder of Cyclone DDS's security plugins (libdds_security_auth.so, ...)")
if(TRELLIS_DDS_SECURITY_PLUGIN_DIR)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/security.cpp PROPERTIES
    COMPILE_DEFINITIONS "TRELLIS_DDS_SECURITY_PLUGIN_DIR=\"${TRELLIS_DDS_SECURITY_PLUGIN_DIR}\"")
else()
  message(STATUS "trellis: Cyclone DDS security plugins not found; DDS Security will look them up by name")
endif()
set_target_properties(trellis_dds PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The validation of ROS 2 sensor messages and the planar laws of their readers (io/dds/ros2/sensor_checks.h):
# pure, on top of the fail-safe verdicts and the WGS-84 geodesy shared with drivers.nmea_gnss (io/drivers).
add_library(trellis_dds_ros2 STATIC ${CMAKE_CURRENT_SOURCE_DIR}/ros2/sensor_checks.cpp)
target_link_libraries(trellis_dds_ros2 PUBLIC trellis_dds trellis_laws trellis_drivers PRIVATE trellis_warnings)
set_target_properties(trellis_dds_ros2 PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Ping-pong latency between two processes on loopback (a benchmark, not a test): docs/dds.md.
if(TRELLIS_BUILD_BENCH)
  add_executable(trellis_dds_latency_bench bench/dds_latency_bench.cpp testing/alloc_counter.cpp)
  target_link_libraries(trellis_dds_latency_bench PRIVATE trellis_dds trellis_warnings)
endif()

# The DDS blocks (io/dds/blocks/*_block.cpp, with their shared support code): an OBJECT library so that their
# registrations are linked; the CLI links it when it exists (apps/trellis/CMakeLists.txt). docs/deploy.md.
file(GLOB _trellis_dds_block_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/blocks/*.cpp)
add_library(trellis_dds_blocks OBJECT ${_trellis_dds_block_sources})
target_link_libraries(trellis_dds_blocks PUBLIC trellis_dds trellis_dds_ros2 trellis_runtime trellis_laws
                      PRIVATE trellis_warnings)
# Lets code linked with the blocks (the CLI's `trellis launch`) know that DDS is built.
target_compile_definitions(trellis_dds_blocks INTERFACE TRELLIS_HAVE_DDS_BLOCKS=1)

# Joystick-to-velocity-command latency through DDS and the runtime, two processes on loopback (a benchmark, not a
# test): docs/performance.md, "Deployment".
if(TRELLIS_BUILD_BENCH)
  add_executable(trellis_deploy_latency_bench bench/deploy_latency_bench.cpp)
  target_link_libraries(trellis_deploy_latency_bench PRIVATE trellis_dds_blocks trellis_blocks trellis_warnings)
endif()
