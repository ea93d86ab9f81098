# I/O: plots and log writers, DDS readers and writers, hardware drivers. Each part has its own folder.
foreach(part plot dds drivers)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
