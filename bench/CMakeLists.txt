# bench/: the benchmark runner (a library the CLI uses) and the benchmark programs
# (Google Benchmark), one bench/<area>.cmake per area.
add_subdirectory(runner)

if(NOT SEMSAFE_BUILD_BENCH)
  return()
endif()
file(GLOB bench_cmake_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${bench_cmake_files})
  include(${f})
endforeach()
