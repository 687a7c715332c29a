# semsafe: simulation and benchmarking harness for semantic CBF safety filters on the FR3.
cmake_minimum_required(VERSION 3.22)
project(semsafe VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SEMSAFE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SEMSAFE_BUILD_BENCH "Build the benchmark programs" ON)
option(SEMSAFE_BUILD_PYTHON "Build the Python bindings (src/python)" ON)
option(SEMSAFE_WERROR "Treat warnings as errors" OFF)

add_compile_options(-Wall -Wextra)
if(SEMSAFE_WERROR)
  add_compile_options(-Werror)
endif()

include(cmake/Dependencies.cmake)
include(cmake/SemsafeTargets.cmake)
include(GoogleTest)

# Where the CLI and the tests find models/ and scenes/ unless SEMSAFE_DATA_DIR is set.
set(SEMSAFE_SOURCE_DATA_DIR "${CMAKE_SOURCE_DIR}")

# Libraries, in data-flow order: core -> sim -> render -> robot -> perception -> context -> filter -> loop -> llm -> bench.
add_subdirectory(src)
add_subdirectory(llm)
add_subdirectory(filter)
add_subdirectory(src/loop)   # the control loop: operator -> diff IK -> filter -> backend
add_subdirectory(bench)
add_subdirectory(src/cli)
if(SEMSAFE_BUILD_PYTHON)
  add_subdirectory(src/python)
endif()

if(SEMSAFE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# `cmake --install build --prefix P`: libraries, headers, CLI, data and find_package(semsafe) files.
include(cmake/SemsafeInstall.cmake)
