# The runtime: block contract, parameters, registry, YAML graph loading and validation, scheduler,
# integrators, logs and metrics.
file(GLOB _runtime_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(trellis_runtime STATIC ${_runtime_sources})
target_link_libraries(trellis_runtime
  PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
          SUNDIALS::sunlinsoldense SUNDIALS::sunnonlinsolfixedpoint trellis_warnings)
