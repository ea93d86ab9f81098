# The runtime: block contract, parameters, registry, YAML graph loading and validation, scheduler,
# integrators, logs and metrics.
#
# trellis_params is the parameter declarations alone (param.h, param_table.h): the paper's laws declare their
# parameters with it and link it without the scheduler, YAML loading or solvers.
add_library(trellis_params STATIC ${CMAKE_CURRENT_SOURCE_DIR}/param.cpp)
target_link_libraries(trellis_params PUBLIC trellis_headers Eigen3::Eigen PRIVATE trellis_warnings)

# trellis_input reads the files a user names (input_file.h: regular files under a size limit); the laws (scenes,
# waypoint tables) and the drivers (CAN maps) link it without the runtime.
add_library(trellis_input STATIC ${CMAKE_CURRENT_SOURCE_DIR}/input_file.cpp)
target_link_libraries(trellis_input PUBLIC trellis_headers PRIVATE trellis_warnings)

file(GLOB _runtime_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM _runtime_sources ${CMAKE_CURRENT_SOURCE_DIR}/param.cpp ${CMAKE_CURRENT_SOURCE_DIR}/input_file.cpp)
add_library(trellis_runtime STATIC ${_runtime_sources})
target_link_libraries(trellis_runtime
  PUBLIC trellis_params trellis_input Eigen3::Eigen yaml-cpp
  PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
          SUNDIALS::sunlinsoldense SUNDIALS::sunnonlinsolfixedpoint ${CMAKE_DL_LIBS} trellis_warnings)

# What a plugin (a shared library of blocks that `trellis` loads, runtime/plugin_loader.h) compiles against: the
# headers and their dependencies, no library. Its references to the runtime are resolved against the program's
# own copy when it is loaded, so that its blocks enter the program's registry (docs/writing-blocks.md, "A plugin").
add_library(trellis_plugin INTERFACE)
target_link_libraries(trellis_plugin INTERFACE trellis_headers Eigen3::Eigen yaml-cpp)
