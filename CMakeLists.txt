cmake_minimum_required(VERSION 3.25)
# C is needed by Cyclone DDS's idlc-generated type support.
project(trellis VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TRELLIS_WITH_DDS "Build the Cyclone DDS I/O blocks and deployment executor" ON)
option(TRELLIS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TRELLIS_BUILD_BENCH "Build the benchmark executables" ON)
option(TRELLIS_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang; instruments the whole build)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)             # target: yaml-cpp (0.7.0 has no namespaced target)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode arkode nvecserial sunmatrixdense sunlinsoldense
             sunnonlinsolfixedpoint)
find_package(Threads REQUIRED)
find_package(MPI COMPONENTS C QUIET)         # optional: trellis sweep across the ranks of an MPI job

include(GNUInstallDirs)

# Warnings for our own code only. Inside BUILD_INTERFACE, so that the installed package (which must list it, as a
# link-only dependency of the static libraries) passes no warning flags to a consumer.
add_library(trellis_warnings INTERFACE)
set(_trellis_warning_flags -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
  # GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string concatenation (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  # GCC 12 also reports members left out of a C++20 designated initializer, although they have default member
  # initializers (HarnessOptions{.period = 0.1}); later GCCs do not.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-missing-field-initializers>)
target_compile_options(trellis_warnings INTERFACE "$<BUILD_INTERFACE:${_trellis_warning_flags}>")

# The fuzzers need every library instrumented for coverage and the sanitizers, so the flags apply to the whole
# build (scripts/fuzz.sh configures build-fuzz/ this way; the normal build is unchanged).
if(TRELLIS_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TRELLIS_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-16 (or later)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every header is included from the repository root (#include "runtime/block.h"); installed, from
# include/trellis. A usage requirement, which the libraries pass on, so that a consumer's targets (find_package or
# add_subdirectory) get the path by linking them.
add_library(trellis_headers INTERFACE)
target_include_directories(trellis_headers INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/trellis>)

add_subdirectory(runtime)
add_subdirectory(blocks)
add_subdirectory(io)
add_subdirectory(apps)
# cmake --install: the program, the libraries with their headers, graphs and docs, and the CMake package
# (find_package(trellis), docs/packaging.md); also the trellis:: names of the targets inside this build.
include(cmake/TrellisInstall.cmake)
add_subdirectory(examples)

if(TRELLIS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(TRELLIS_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Installing (and so cpack, which the package tests run inside this build tree while other tests use it) takes
# what is built and never starts a build of its own: build first, then install or package.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

# cpack: the Debian package (docs/packaging.md); not when trellis is a subdirectory of another project.
if(PROJECT_IS_TOP_LEVEL)
  include(cmake/TrellisDebianPackage.cmake)
endif()
