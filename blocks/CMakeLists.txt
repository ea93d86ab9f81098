# The block library, in three layers:
#   trellis_laws   the paper's laws and other block mathematics as pure functions (Eigen and the parameter
#                  declarations of runtime/param.h only, no scheduler);
#   trellis_nmpc   the NMPC solver (blocks/controller/nmpc), also pure;
#   trellis_blocks the thin block wrappers (files named *_block.cpp) that register with the runtime.
# The wrappers are an OBJECT library so that their self-registration is never dropped by the linker.
file(GLOB_RECURSE _all_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(_law_sources "")
set(_nmpc_sources "")
set(_block_sources "")
foreach(src IN LISTS _all_sources)
  if(src MATCHES "_block\\.cpp$")
    list(APPEND _block_sources ${src})
  elseif(src MATCHES "/controller/nmpc/")
    list(APPEND _nmpc_sources ${src})
  else()
    list(APPEND _law_sources ${src})
  endif()
endforeach()

# A layer with no sources yet is an INTERFACE library, so that the tree configures while it grows.
function(_trellis_layer name kind)
  if(ARGN)
    add_library(${name} ${kind} ${ARGN})
    target_link_libraries(${name} PRIVATE trellis_warnings)
  else()
    add_library(${name} INTERFACE)
  endif()
endfunction()

_trellis_layer(trellis_laws STATIC ${_law_sources})
_trellis_layer(trellis_nmpc STATIC ${_nmpc_sources})
_trellis_layer(trellis_blocks OBJECT ${_block_sources})

foreach(lib trellis_laws trellis_nmpc trellis_blocks)
  get_target_property(_type ${lib} TYPE)
  if(_type STREQUAL "INTERFACE_LIBRARY")
    set(_link INTERFACE)
  else()
    set(_link PUBLIC)
  endif()
  if(lib STREQUAL "trellis_blocks")
    target_link_libraries(${lib} ${_link} trellis_runtime trellis_laws trellis_nmpc)
  else()
    target_link_libraries(${lib} ${_link} trellis_params trellis_input Eigen3::Eigen yaml-cpp)
  endif()
endforeach()
