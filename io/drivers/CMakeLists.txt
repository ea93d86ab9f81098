# Hardware drivers (docs/deploy.md, "Hardware drivers"), in two layers:
#   trellis_drivers        the pure parsers and converters (NMEA 0183, WGS-84 geodesy, evdev events, CAN message
#                          maps, Xsens MT binary) and the non-blocking device helpers; no runtime, testable alone;
#   trellis_driver_blocks  the thin driver blocks (*_block.cpp), an OBJECT library so that their registrations are
#                          linked; the CLI links it when it exists (apps/trellis/CMakeLists.txt).
# Linux only (evdev, SocketCAN, termios).
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Linux")
  return()
endif()

file(GLOB _trellis_driver_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(_trellis_driver_lib_sources "")
set(_trellis_driver_block_sources "")
foreach(src IN LISTS _trellis_driver_sources)
  if(src MATCHES "_block\\.cpp$")
    list(APPEND _trellis_driver_block_sources ${src})
  else()
    list(APPEND _trellis_driver_lib_sources ${src})
  endif()
endforeach()

add_library(trellis_drivers STATIC ${_trellis_driver_lib_sources})
target_link_libraries(trellis_drivers PUBLIC trellis_headers Eigen3::Eigen yaml-cpp trellis_input PRIVATE trellis_warnings)

if(NOT _trellis_driver_block_sources)
  return()
endif()
add_library(trellis_driver_blocks OBJECT ${_trellis_driver_block_sources})
target_link_libraries(trellis_driver_blocks PUBLIC trellis_drivers trellis_runtime PRIVATE trellis_warnings)
