add_executable(trellis main.cpp commands.cpp params_command.cpp plots.cpp launch.cpp)
target_link_libraries(trellis PRIVATE trellis_runtime trellis_blocks trellis_plot trellis_warnings)
# I/O block libraries (OBJECT libraries, so that their registrations are linked) join when they are built.
foreach(io_blocks trellis_dds_blocks trellis_driver_blocks)
  if(TARGET ${io_blocks})
    target_link_libraries(trellis PRIVATE ${io_blocks})
  endif()
endforeach()
