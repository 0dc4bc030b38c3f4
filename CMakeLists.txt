cmake_minimum_required(VERSION 3.22)
project(kite_guidance VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the 10 ms loop and the faster-than-real-time runs need it.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(KITE_WERROR "Treat warnings in project code as errors" ON)
option(KITE_BUILD_TESTS "Build the tests" ON)
option(KITE_BUILD_BENCH "Build the benchmarks" ON)
# CI's second build (.ci/run, build dir build-asan): Debug, so that the asserts run, with
# AddressSanitizer and UndefinedBehaviorSanitizer on every target (generated code included);
# any finding aborts the test that made it (no recovery).
option(KITE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
if(KITE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets of the untrusted-input code (tests/fuzz: the hardware-link validator and
# the MCAP reader), clang only, build dir build-fuzz; every target is also built with
# ASan + UBSan so that a memory error or undefined behaviour is a crash the fuzzer reports.
option(KITE_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(KITE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KITE_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++, deploy/setup.sh installs it)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Threads REQUIRED)
if(KITE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
endif()
if(KITE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Warnings for project code only (generated code gets none of these).
add_library(kite_warnings INTERFACE)
target_compile_options(kite_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wcast-align -Wunused -Woverloaded-virtual -Wnull-dereference
  -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
if(KITE_WERROR)
  target_compile_options(kite_warnings INTERFACE -Werror)
endif()

include(cmake/kite.cmake)

# Every folder with a CMakeLists.txt under these joins the build on its own, so that
# adding a library, service or test never touches this file.
add_subdirectory(idl)
foreach(area common services tools bench tests)
  file(GLOB _dirs LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/${area}/*)
  list(SORT _dirs)
  foreach(_d ${_dirs})
    if(IS_DIRECTORY ${_d} AND EXISTS ${_d}/CMakeLists.txt)
      add_subdirectory(${_d})
    endif()
  endforeach()
endforeach()

# After every folder: the install layout of /opt/kite (cmake/install.cmake).
include(cmake/install.cmake)
