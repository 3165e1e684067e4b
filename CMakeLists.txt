cmake_minimum_required(VERSION 3.20)
project(ehs_rig VERSION 0.1.0 LANGUAGES CXX)

# One build for everything. Middleware-free libraries (plant_sim, controller,
# supervisor, config) never link Fast DDS; only services/ and dashboard_cli/ do.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(EHS_WERROR "Treat warnings as errors (on in CI)" OFF)
option(EHS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(EHS_BUILD_BENCH "Build the Google Benchmark harnesses" ON)
option(EHS_BUILD_DDS "Build the Fast DDS services (services/, dashboard_cli/)" ON)

# Warnings for our own targets only (generated code is compiled separately).
add_library(ehs_warnings INTERFACE)
target_compile_options(ehs_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused -Woverloaded-virtual
  -Wconversion -Wno-sign-conversion -Wdouble-promotion -Wformat=2)
if(EHS_WERROR)
  target_compile_options(ehs_warnings INTERFACE -Werror)
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Protobuf REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)

# Where shipped configuration lives, so binaries find presets without a path.
set(EHS_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/configs")

# Each folder is one part of the architecture (docs/architecture.md).
function(ehs_add_parts)
  foreach(dir ${ARGN})
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
      add_subdirectory(${dir})
    endif()
  endforeach()
endfunction()

ehs_add_parts(common idl config plant_sim controller supervisor run recording sim)

if(EHS_BUILD_DDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps 2.9 REQUIRED)
  ehs_add_parts(services dashboard_cli)
endif()

# Benchmarks first: tests/bench runs the rig benchmark's command line.
if(EHS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(EHS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
