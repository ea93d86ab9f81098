# A project that uses an installed trellis (tests/package/consumer_test.sh): its own block, linked into its own
# program together with the built-in blocks.
cmake_minimum_required(VERSION 3.25)
project(trellis_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

if(NOT TARGET trellis::blocks)
  find_package(trellis 0.1 REQUIRED)
endif()

add_executable(trellis_consumer main.cpp offset_block.cpp)
# trellis::blocks brings the built-in blocks (object files, so that every registration is linked) and the runtime.
target_link_libraries(trellis_consumer PRIVATE trellis::blocks)
