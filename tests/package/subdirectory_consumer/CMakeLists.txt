# The consumer of tests/package/consumer with trellis added as a subdirectory (tests/package/consumer_test.sh):
# the trellis:: names and the include paths come from the targets, as with find_package.
cmake_minimum_required(VERSION 3.25)
project(trellis_subdirectory_consumer LANGUAGES C CXX)
set(TRELLIS_SOURCE_DIR "" CACHE PATH "The trellis source tree")
add_subdirectory(${TRELLIS_SOURCE_DIR} trellis)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../consumer consumer)
