# Install rules and the CMake package `trellis` (docs/packaging.md). In one file, with every target looked up by
# name, so that a part that is not built (TRELLIS_WITH_DDS=OFF; the drivers off Linux) is left out, and headers
# installed by directory and pattern, so that files added to or removed from a folder need no change here.
include(CMakePackageConfigHelpers)

set(TRELLIS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/trellis CACHE STRING
    "Where the CMake package files (trellisConfig.cmake, ...) are installed, under the prefix")

# The libraries, exported as trellis::<name without the trellis_ prefix>: trellis::runtime, trellis::blocks, ...
# trellis_warnings is exported because the static libraries list it as a link-only dependency; installed, it is
# empty (its flags are BUILD_INTERFACE).
set(_trellis_libraries trellis_headers trellis_warnings trellis_plugin trellis_params trellis_input trellis_runtime
    trellis_laws trellis_nmpc trellis_blocks trellis_plot trellis_drivers trellis_driver_blocks trellis_dds_types
    trellis_dds trellis_dds_ros2 trellis_dds_blocks)
set(_trellis_installed "")
foreach(target IN LISTS _trellis_libraries)
  if(TARGET ${target})
    string(REGEX REPLACE "^trellis_" "" _export_name ${target})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${_export_name})
    # The same name inside this build, so that a project that adds trellis with add_subdirectory() links
    # trellis::runtime as one that finds it installed does.
    add_library(trellis::${_export_name} ALIAS ${target})
    list(APPEND _trellis_installed ${target})
  endif()
endforeach()

add_executable(trellis::trellis ALIAS trellis)

# The block libraries are OBJECT libraries: their object files are installed, so that a consumer that links
# trellis::blocks gets every registration (a static archive would let the linker drop them).
install(TARGETS trellis ${_trellis_installed} EXPORT trellisTargets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}/trellis
        OBJECTS DESTINATION ${CMAKE_INSTALL_LIBDIR}/trellis/objects)

# Headers keep their paths from the repository root: #include "runtime/block.h" finds include/trellis/runtime/block.h.
set(_trellis_header_dirs runtime blocks io/plot)
if(TARGET trellis_drivers)
  list(APPEND _trellis_header_dirs io/drivers)
endif()
if(TARGET trellis_dds)
  list(APPEND _trellis_header_dirs io/dds)
  # The C type support that idlc generated (builtin_interfaces.h, geometry_msgs.h, ...), which io/dds includes.
  install(DIRECTORY ${PROJECT_BINARY_DIR}/io/dds/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/trellis/idl
          FILES_MATCHING PATTERN "*.h" PATTERN "CMakeFiles" EXCLUDE)
endif()
foreach(dir IN LISTS _trellis_header_dirs)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/trellis/${dir}
          FILES_MATCHING PATTERN "*.h"
          PATTERN "bench" EXCLUDE PATTERN "testing" EXCLUDE PATTERN "ros2" EXCLUDE PATTERN "idl" EXCLUDE
          PATTERN "maps" EXCLUDE)
endforeach()

# Graphs into share/trellis/graphs, beside the files they name by relative path (deployment graphs name CAN maps
# as ../../io/drivers/maps/...).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/graphs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/trellis/graphs)
if(EXISTS ${PROJECT_SOURCE_DIR}/io/drivers/maps)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/io/drivers/maps/ DESTINATION ${CMAKE_INSTALL_DATADIR}/trellis/io/drivers/maps)
endif()

# The documentation, and the example plugin as a project to copy.
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/plugin/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples/plugin)

# The CMake package: find_package(trellis) in a consumer.
install(EXPORT trellisTargets NAMESPACE trellis:: DESTINATION ${TRELLIS_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/trellisConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/trellisConfig.cmake
                              INSTALL_DESTINATION ${TRELLIS_INSTALL_CMAKEDIR})
# Until 1.0 a minor version may change the block API: only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/trellisConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/trellisConfig.cmake ${PROJECT_BINARY_DIR}/trellisConfigVersion.cmake
        DESTINATION ${TRELLIS_INSTALL_CMAKEDIR})
