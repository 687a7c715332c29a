# bench/: benchmark programs (Google Benchmark) and, later, the benchmark runner.
if(NOT SEMSAFE_BUILD_BENCH)
  return()
endif()
file(GLOB bench_cmake_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${bench_cmake_files})
  include(${f})
endforeach()
