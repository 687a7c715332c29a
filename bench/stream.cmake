# bench_stream: round trip of a command over the stream socket (REQ client -> StreamOperator ->
# the control loop of a MuJoCo episode, or diff IK and the filter alone -> reply) at 45 Hz and
# 1 kHz pacing, median and p99.
if(TARGET semsafe_stream AND TARGET semsafe_runner)
  semsafe_benchmark(bench_stream SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_stream.cpp DEPS semsafe_stream semsafe_runner)
  target_include_directories(bench_stream PRIVATE ${PROJECT_SOURCE_DIR}/tests)   # support/test_data.h: a temporary folder
endif()
