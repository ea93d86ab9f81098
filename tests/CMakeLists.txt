# trellis_test(<name> SOURCES <files...> LIBS <targets...>): one GoogleTest executable registered with CTest.
# Tests run from the repository root so that they can name graphs/ and tests/data/ files by relative path.
function(trellis_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} trellis_headers GTest::gtest GTest::gtest_main trellis_warnings)
  # Test names carry their executable ("runtime_tests.Solver.X"), so `ctest -R runtime_tests` selects a binary.
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${name}."
                       PROPERTIES LABELS "${T_LABELS}")
endfunction()

# Link it to count heap allocations (it interposes the C allocator): tests/support/allocation_counter.h.
add_library(trellis_allocation_counter OBJECT support/allocation_counter.cpp)
target_link_libraries(trellis_allocation_counter PRIVATE trellis_headers)

# TRELLIS_TEST_DIRS limits the build to some tests/ subfolders (e.g. "runtime;blocks") while working on them.
set(TRELLIS_TEST_DIRS "" CACHE STRING "Only these tests/ subfolders (empty: all)")
file(GLOB _test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS _test_dirs)
  get_filename_component(_name ${dir} NAME)
  if(TRELLIS_TEST_DIRS AND NOT _name IN_LIST TRELLIS_TEST_DIRS)
    continue()
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT _name STREQUAL "support")
    add_subdirectory(${dir})
  endif()
endforeach()
